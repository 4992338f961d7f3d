// Run controls: pause and step, how things are shown, and the processing options.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/options.h"
#include "core/yaml_reader.h"
#include "monitor/panels.h"
#include "monitor/preset_options.h"
#include "robot/config_file.h"

namespace tofguard::monitor {

namespace {

bool SliderDouble(const char* label, double* value, double lo, double hi, const char* format) {
  float v = static_cast<float>(*value);
  if (!ImGui::SliderFloat(label, &v, static_cast<float>(lo), static_cast<float>(hi), format)) {
    return false;
  }
  *value = v;
  return true;
}

const ImVec4 kChanged(0.55f, 0.35f, 0.05f, 1.0f);  // frame of an option the preset sets otherwise

// A slider over the option's whole range, logarithmic where it spans decades.
bool NumberWidget(const char* label, const OptionField& f) {
  double value = f.Get();
  const bool decades = f.min >= 0.0 && f.max >= 1000.0 * std::max(f.min, 1e-3);
  const ImGuiSliderFlags flags =
      ImGuiSliderFlags_AlwaysClamp | (decades ? ImGuiSliderFlags_Logarithmic : 0);
  bool changed = false;
  if (f.kind == OptionField::Kind::kInteger) {
    int64_t v = static_cast<int64_t>(value);
    const int64_t lo = static_cast<int64_t>(f.min);
    const int64_t hi = static_cast<int64_t>(f.max);
    changed = ImGui::SliderScalar(label, ImGuiDataType_S64, &v, &lo, &hi, "%lld", flags);
    value = static_cast<double>(v);
  } else {
    changed =
        ImGui::SliderScalar(label, ImGuiDataType_Double, &value, &f.min, &f.max, "%.4g", flags);
  }
  if (changed) f.Set(value);
  return changed;
}

// One option's widget, chosen by its kind, with its tooltip.
void OptionWidget(const OptionControl& c, float reserve_w) {
  const OptionField& f = c.field;
  const std::string label = c.label + "##" + f.key;
  // The widget gives way to its label, so that a long option name is never cut.
  const float label_w =
      ImGui::CalcTextSize(c.label.c_str()).x + ImGui::GetStyle().ItemInnerSpacing.x;
  const float width = ImGui::GetContentRegionAvail().x - label_w - reserve_w;
  ImGui::SetNextItemWidth(std::max(width, 4.0f * ImGui::GetFontSize()));
  switch (f.kind) {
    case OptionField::Kind::kNumber:
    case OptionField::Kind::kInteger:
      NumberWidget(label.c_str(), f);
      break;
    case OptionField::Kind::kFlag:
      ImGui::Checkbox(label.c_str(), f.flag);
      break;
    case OptionField::Kind::kChoice: {
      int index = static_cast<int>(f.Get());
      if (ImGui::Combo(label.c_str(), &index, f.names.data(), static_cast<int>(f.names.size()))) {
        f.Set(index);
      }
      break;
    }
    case OptionField::Kind::kText:
      ImGui::InputText(label.c_str(), f.text);
      break;
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", c.tooltip.c_str());
}

// Every processing option, one tree node per step; `preset` (may be null) marks those that
// differ from it, each with a reset.
void ProcessingWidgets(const engine::RobotConfig& robot, const engine::ProcessingOptions* preset,
                       engine::ProcessingOptions* o) {
  const std::vector<OptionControl> controls = ProcessingControls(robot, o);
  std::vector<OptionField> preset_fields;
  if (preset != nullptr) {
    preset_fields = ListOptions(const_cast<engine::ProcessingOptions&>(*preset));
  }
  std::string section;
  bool open = false;
  for (size_t i = 0; i < controls.size(); ++i) {
    const OptionControl& c = controls[i];
    if (c.section != section) {
      if (open) ImGui::TreePop();
      section = c.section;
      open = ImGui::TreeNodeEx(section.c_str(),
                               section == "floor" ? ImGuiTreeNodeFlags_DefaultOpen : 0);
    }
    if (!open) continue;
    const bool differs = preset != nullptr && !c.field.Equals(preset_fields[i]);
    if (differs) ImGui::PushStyleColor(ImGuiCol_FrameBg, kChanged);
    // Room for the reset button after a differing option's label.
    const ImGuiStyle& style = ImGui::GetStyle();
    const float reset_w =
        differs ? ImGui::CalcTextSize("reset").x + 2.0f * style.FramePadding.x + style.ItemSpacing.x
                : 0.0f;
    OptionWidget(c, reset_w);
    if (!differs) continue;
    ImGui::PopStyleColor();
    ImGui::SameLine();
    if (ImGui::Button(("reset##" + c.field.key).c_str())) c.field.CopyFrom(preset_fields[i]);
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("back to the preset's value (%s)", c.field.key.c_str());
    }
  }
  if (open) ImGui::TreePop();
}

// The preset to compare with: a combo of the built-in presets ("none" first); loads the
// selected preset's options into c->preset_options.
void PresetSelector(const DashboardInput& in, ControlsState* c) {
  if (!c->preset_chosen) {
    c->preset = in.config->preset;
    c->preset_chosen = true;
  }
  if (ImGui::BeginCombo("preset", c->preset.empty() ? "none" : c->preset.c_str())) {
    if (ImGui::Selectable("none", c->preset.empty())) c->preset.clear();
    for (const std::string& name : robot::PresetNames()) {
      if (ImGui::Selectable(name.c_str(), name == c->preset)) c->preset = name;
    }
    ImGui::EndCombo();
  }
  if (c->preset != c->preset_loaded) {
    c->preset_loaded = c->preset;
    c->preset_options.reset();
    if (!c->preset.empty()) {
      try {
        c->preset_options = PresetRobot(*in.config, c->preset).processing;
      } catch (const ConfigError& e) {
        c->message = e.what();
        c->message_is_error = true;
      }
    }
  }
}

const char* const kClassShort[kPixelClassCount] = {"none", "unrel.", "floor", "obst.", "drop"};

// The floor-calibration wizard: start, progress, the result per camera, commit or discard.
void FloorWizard(const DashboardInput& in, ControlsState* c, DashboardActions* actions) {
  robot::FloorCalibrationWizard& w = *c->wizard;
  using State = robot::FloorCalibrationWizard::State;
  ImGui::TextWrapped(
      "Point the cameras at free, flat floor; the wizard averages the next "
      "frames into floor models and judges them before use.");
  if (w.state() == State::kIdle) {
    ImGui::SliderInt("frames", &c->wizard_frames, 1, 100);
    if (ImGui::Button("Calibrate")) w.Start(c->wizard_frames);
    return;
  }
  char label[32];
  std::snprintf(label, sizeof(label), "%.0f %% of %d frames", 100.0 * w.progress(), w.frames());
  ImGui::ProgressBar(static_cast<float>(w.progress()), ImVec2(-1.0f, 0.0f), label);
  if (w.state() == State::kCollecting) {
    if (ImGui::Button("Cancel")) w.Discard();
    return;
  }
  const int cameras = static_cast<int>(in.config->cameras.size());
  if (ImGui::BeginTable("calibration", cameras + 1, ImGuiTableFlags_BordersInnerH)) {
    ImGui::TableSetupColumn("");
    for (int i = 0; i < cameras; ++i) {
      ImGui::TableSetupColumn(in.config->cameras[i].name.c_str());
    }
    ImGui::TableHeadersRow();
    auto row = [&](const char* name, auto&& cell) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextWrapped("%s", name);
      for (int i = 0; i < cameras; ++i) {
        ImGui::TableSetColumnIndex(i + 1);
        cell(w.results()[i], in.config->cameras[i]);
      }
    };
    using Result = robot::CameraCalibrationResult;
    row("valid pixels",
        [](const Result& r, auto&) { ImGui::TextWrapped("%.1f %%", 100 * r.valid_share); });
    row("residual RMS",
        [](const Result& r, auto&) { ImGui::TextWrapped("%.1f mm", 1e3 * r.residual_rms_m); });
    row("floor pitch", [](const Result& r, const CameraConfig& cam) {
      ImGui::TextWrapped("%+.2f deg (mount %.1f)", r.pitch_deg, cam.mount.pitch_rad * 57.29578);
    });
    row("floor roll", [](const Result& r, const CameraConfig& cam) {
      ImGui::TextWrapped("%+.2f deg (mount %.1f)", r.roll_deg, cam.mount.roll_rad * 57.29578);
    });
    row("floor height", [](const Result& r, const CameraConfig& cam) {
      ImGui::TextWrapped("%+.1f cm (mount %.2f m)", 1e2 * r.height_m, cam.mount.z_m);
    });
    for (int k : {static_cast<int>(PixelClass::kFloor), static_cast<int>(PixelClass::kObstacle),
                  static_cast<int>(PixelClass::kNegative)}) {
      const std::string name = std::string(kClassShort[k]) + " before/after";
      row(name.c_str(),
          [k](const Result& r, auto&) { ImGui::TextWrapped("%d / %d", r.before[k], r.after[k]); });
    }
    row("verdict", [](const Result& r, auto&) {
      ImGui::PushStyleColor(
          ImGuiCol_Text, r.pass ? ImVec4(0.5f, 1.0f, 0.5f, 1.0f) : ImVec4(1.0f, 0.4f, 0.4f, 1.0f));
      ImGui::TextWrapped("%s", r.verdict.c_str());
      ImGui::PopStyleColor();
    });
    ImGui::EndTable();
  }
  ImGui::InputText("model file", &c->floor_model_path);
  if (ImGui::Button(w.pass() ? "Commit" : "Commit anyway")) actions->commit_floor = true;
  SameLineIfFits("Discard");
  if (ImGui::Button("Discard")) w.Discard();
}

}  // namespace

namespace {

// A replay's position: a slider over its cycles (released: seek there), back to the start and
// one cycle back. Seeking starts a new engine at that cycle, so the filters restart.
void DrawSeek(const DashboardInput& in, ControlsState* c, DashboardActions* actions) {
  const hw::RecordingIndex& index = *in.replay;
  const int last = static_cast<int>(index.cycles() - 1);
  const int current =
      in.snapshot->valid ? static_cast<int>(std::min<uint64_t>(in.snapshot->cycle, last)) : 0;
  if (!c->seek_dragging) c->seek_cycle = current;
  if (ImGui::Button("|<")) actions->seek = 0;
  ImGui::SameLine();
  ImGui::BeginDisabled(current == 0);
  if (ImGui::Button("<")) actions->seek = current - 1;
  ImGui::EndDisabled();
  ImGui::SameLine();
  const std::string label = "seq " + std::to_string(index.seq(c->seek_cycle)) + " (cycle %d)";
  ImGui::SliderInt("##seek", &c->seek_cycle, 0, last, label.c_str(), ImGuiSliderFlags_AlwaysClamp);
  c->seek_dragging = ImGui::IsItemActive();
  if (ImGui::IsItemDeactivatedAfterEdit() && c->seek_cycle != current) {
    actions->seek = c->seek_cycle;
  }
  ImGui::SameLine();
  ImGui::Text("of %d", last + 1);
}

}  // namespace

DashboardActions DrawControlsPanel(const DashboardInput& in, ControlsState* c,
                                   MonitorOptions* display) {
  DashboardActions actions;
  if (!c->edit_loaded) {
    c->edit = in.engine_options;
    c->edit_loaded = true;
  }
  ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  // A tab asked for from outside (a snapshot, a test) is selected once.
  auto tab_flags = [c](ControlsTab tab) {
    if (c->select_tab != tab) return ImGuiTabItemFlags_None;
    c->select_tab.reset();
    return ImGuiTabItemFlags_SetSelected;
  };
  if (ImGui::BeginTabBar("controls")) {
    if (ImGui::BeginTabItem("Run", nullptr, tab_flags(ControlsTab::kRun))) {
      ImGui::BeginDisabled(!in.interactive || in.finished);
      if (ImGui::Button(in.paused ? "Resume" : "Pause")) actions.toggle_pause = true;
      ImGui::SameLine();
      ImGui::BeginDisabled(!in.paused);
      if (ImGui::Button("Step")) actions.step = true;
      ImGui::EndDisabled();
      ImGui::EndDisabled();
      ImGui::SameLine();
      ImGui::TextUnformatted(!in.interactive ? "snapshot"
                             : in.finished   ? "finished"
                             : in.paused     ? "paused"
                                             : "running");
      float opacity = static_cast<float>(display->class_opacity);
      if (ImGui::SliderFloat("class opacity", &opacity, 0.0f, 1.0f, "%.2f")) {
        display->class_opacity = opacity;
      }
      float range[2] = {static_cast<float>(display->depth_min_m),
                        static_cast<float>(display->depth_max_m)};
      if (ImGui::DragFloat2("depth range m", range, 0.01f, 0.0f, 10.0f, "%.2f") &&
          range[1] > range[0] + 0.05f) {
        display->depth_min_m = range[0];
        display->depth_max_m = range[1];
      }
      SliderDouble("top-down range", &display->top_down_range_m, 0.5, 8.0, "%.1f m");
      // What the cameras' first image shows, and in which colours: one line for both.
      const float half =
          0.5f * (ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize("image colours").x -
                  4.0f * ImGui::GetStyle().ItemInnerSpacing.x);
      int first = static_cast<int>(display->first_image);
      ImGui::SetNextItemWidth(half);
      if (ImGui::Combo("image", &first, kFirstImageNames, IM_ARRAYSIZE(kFirstImageNames))) {
        display->first_image = static_cast<FirstImage>(first);
      }
      if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("a camera's first image: depth in the colour map, or amplitude in grey");
      }
      ImGui::SameLine();
      int map = static_cast<int>(display->depth_colormap);
      ImGui::SetNextItemWidth(half);
      if (ImGui::Combo("colours", &map, kDepthColormapNames, IM_ARRAYSIZE(kDepthColormapNames))) {
        display->depth_colormap = static_cast<DepthColormap>(map);
      }
      // The simulated scene: choosing one restarts the sensors and the engine between cycles.
      auto scene_name = [](const std::string& path) {
        return path.empty() ? std::string("default (embedded)")
                            : std::filesystem::path(path).stem().string();
      };
      ImGui::BeginDisabled(!in.interactive);
      if (!in.remote.empty()) {
        ImGui::TextWrapped("robot %s (connected: view only)", in.remote.c_str());
      } else if (in.replay != nullptr && in.replay->cycles() > 0) {
        DrawSeek(in, c, &actions);
      } else if (in.drive) {
        ImGui::Text("course %s (a drive: no scene to switch)",
                    std::filesystem::path(in.scene).stem().string().c_str());
      } else if (ImGui::BeginCombo("scene", scene_name(in.scene).c_str())) {
        for (const std::string& path : in.scenes) {
          if (ImGui::Selectable(scene_name(path).c_str(), path == in.scene) && path != in.scene) {
            actions.scene = path;
          }
        }
        ImGui::EndCombo();
      }
      ImGui::EndDisabled();
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Processing", nullptr, tab_flags(ControlsTab::kProcessing))) {
      ImGui::BeginDisabled(!in.interactive);
      PresetSelector(in, c);
      const engine::ProcessingOptions* preset = c->preset_options ? &*c->preset_options : nullptr;
      if (preset != nullptr) {
        const size_t changed = DifferingOptions(c->edit, *preset).size();
        ImGui::TextDisabled("%zu option(s) differ from preset %s", changed, c->preset.c_str());
        SameLineIfFits("reset all");
        if (ImGui::Button("reset all")) ResetAll(*preset, &c->edit);
        SameLineIfFits("apply preset");
        if (ImGui::Button("apply preset")) {
          ResetAll(*preset, &c->edit);
          actions.apply = c->edit;
        }
      }
      ProcessingWidgets(*in.config, preset, &c->edit);
      if (ImGui::Button("Apply")) actions.apply = c->edit;
      SameLineIfFits("Revert");
      if (ImGui::Button("Revert")) c->edit = in.engine_options;
      SameLineIfFits("Save");
      if (ImGui::Button("Save")) actions.save_options = true;
      SameLineIfFits("Load");
      if (ImGui::Button("Load")) actions.load_options = true;
      ImGui::InputText("file", &c->options_path);
      ImGui::EndDisabled();
      ImGui::EndTabItem();
    }
    if (c->wizard && ImGui::BeginTabItem("Floor calibration", nullptr,
                                         tab_flags(ControlsTab::kFloorCalibration))) {
      ImGui::BeginDisabled(!in.interactive);
      FloorWizard(in, c, &actions);
      ImGui::EndDisabled();
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::PopItemWidth();
  if (!c->message.empty()) {
    const ImVec4 colour =
        c->message_is_error ? ImVec4(1.0f, 0.4f, 0.4f, 1.0f) : ImVec4(0.6f, 1.0f, 0.6f, 1.0f);
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%s", c->message.c_str());
    ImGui::PopStyleColor();
  }
  return actions;
}

}  // namespace tofguard::monitor
