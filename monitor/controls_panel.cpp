// Run controls: pause and step, how things are shown, and the processing options.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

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

// Draws `widget`; if option `key` differs from the preset's, with a marked frame and a reset.
template <typename Widget>
void Marked(const std::string& key, const engine::ProcessingOptions* preset,
            engine::ProcessingOptions* o, Widget&& widget) {
  const bool differs = preset != nullptr && Differs(key, *o, *preset);
  if (differs) ImGui::PushStyleColor(ImGuiCol_FrameBg, kChanged);
  widget();
  if (!differs) return;
  ImGui::PopStyleColor();
  ImGui::SameLine();
  if (ImGui::SmallButton(("reset##" + key).c_str())) ResetOption(key, *preset, o);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("back to the preset's value (%s)", key.c_str());
}

// The live options; `preset` (may be null) marks those that differ from it.
void ProcessingWidgets(const engine::ProcessingOptions* preset, engine::ProcessingOptions* o) {
  using Kind = nodes::SmoothingOptions::Kind;
  Marked("smoothing.kind", preset, o, [&] {
    int kind = static_cast<int>(o->smoothing.kind);
    const char* kinds[] = {"off", "mean", "gaussian", "median"};
    if (ImGui::Combo("smoothing", &kind, kinds, 4)) o->smoothing.kind = static_cast<Kind>(kind);
  });
  Marked("smoothing.kernel", preset, o, [&] {
    int kernel_index = std::clamp((o->smoothing.kernel - 3) / 2, 0, 2);
    const char* kernels[] = {"3x3", "5x5", "7x7"};
    if (ImGui::Combo("kernel", &kernel_index, kernels, 3)) {
      o->smoothing.kernel = 3 + 2 * kernel_index;
    }
  });
  // The floor test per camera, switched between cycles (the engine refuses "calibrated" for a
  // camera without a floor model, and says so).
  const char* methods[] = {"simple", "calibrated", "ransac", "slope"};
  for (int i = 0; i < engine::kCameraCount; ++i) {
    Marked("floor.method[" + std::to_string(i) + "]", preset, o, [&] {
      int method = static_cast<int>(o->floor_method[i]);
      const std::string label = std::string("floor test ") + (i == 0 ? "A" : "B");
      if (ImGui::Combo(label.c_str(), &method, methods, 4)) {
        o->floor_method[i] = static_cast<nodes::FloorMethod>(method);
      }
    });
  }
  auto slider = [&](const char* key, const char* label, double* value, double lo, double hi,
                    const char* format) {
    Marked(key, preset, o, [&] { SliderDouble(label, value, lo, hi, format); });
  };
  slider("uncertainty.threshold_m", "dL threshold", &o->uncertainty.threshold_m, 0.05, 1.0,
         "%.2f m");
  slider("floor.threshold", "floor threshold", &o->floor.threshold,
         nodes::FloorOptions::kMinThreshold, 0.3, "%.3f");
  slider("floor.unreliable_negative_threshold", "drop thr. unreliable",
         &o->floor.unreliable_negative_threshold, 0.05, 0.5, "%.2f");
  slider("floor.noise_sigmas", "noise window (sd)", &o->floor.noise_sigmas, 0.0, 10.0, "%.1f");
  slider("floor.frame_offset_max_m", "frame offset max", &o->floor.frame_offset_max_m, 0.0,
         nodes::FloorOptions::kMaxFrameOffset, "%.3f m");
  Marked("floor.extrapolate_reference", preset, o,
         [&] { ImGui::Checkbox("extrapolated reference", &o->floor.extrapolate_reference); });
  slider("floor.amplitude_correction_below", "amplitude corr. below",
         &o->floor.amplitude_correction_below, 0.0, 1.0, "%.2f");
  slider("floor.amplitude_correction_above", "amplitude corr. above",
         &o->floor.amplitude_correction_above, 0.0, 10.0, "%.1f");
  slider("floor.ransac.inlier_distance_m", "RANSAC band", &o->ransac.inlier_distance_m, 0.002, 0.05,
         "%.3f m");
  Marked("floor.ransac.max_iterations", preset, o,
         [&] { ImGui::SliderInt("RANSAC iterations", &o->ransac.max_iterations, 1, 500); });
  slider("projection.max_height_m", "max height", &o->projection.max_height_m, 0.05, 2.0, "%.2f m");
  slider("projection.range_correction_above", "range corr. above",
         &o->projection.range_correction_above, 0.0, 10.0, "%.1f");
  slider("projection.range_correction_margin_m", "range corr. margin",
         &o->projection.range_correction_margin_m, 0.0, 0.2, "%.3f m");
  slider("speed.detection_distance_m", "detection dist.", &o->speed.detection_distance_m, 0.05, 1.0,
         "%.2f m");
  slider("speed.deceleration_mps2", "deceleration", &o->speed.deceleration_mps2, 0.1, 3.0,
         "%.2f m/s2");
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
      "Point both cameras at free, flat floor; the wizard averages the next "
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
  if (ImGui::BeginTable("calibration", 3, ImGuiTableFlags_BordersInnerH)) {
    ImGui::TableSetupColumn("");
    for (int i = 0; i < engine::kCameraCount; ++i) {
      ImGui::TableSetupColumn(in.config->cameras[i].name.c_str());
    }
    ImGui::TableHeadersRow();
    auto row = [&](const char* name, auto&& cell) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(name);
      for (int i = 0; i < engine::kCameraCount; ++i) {
        ImGui::TableSetColumnIndex(i + 1);
        cell(w.results()[i], in.config->cameras[i]);
      }
    };
    using Result = robot::CameraCalibrationResult;
    row("valid pixels",
        [](const Result& r, auto&) { ImGui::Text("%.1f %%", 100 * r.valid_share); });
    row("residual RMS",
        [](const Result& r, auto&) { ImGui::Text("%.1f mm", 1e3 * r.residual_rms_m); });
    row("floor pitch", [](const Result& r, const CameraConfig& cam) {
      ImGui::Text("%+.2f deg (mount %.1f)", r.pitch_deg, cam.mount.pitch_rad * 57.29578);
    });
    row("floor roll", [](const Result& r, const CameraConfig& cam) {
      ImGui::Text("%+.2f deg (mount %.1f)", r.roll_deg, cam.mount.roll_rad * 57.29578);
    });
    row("floor height", [](const Result& r, const CameraConfig& cam) {
      ImGui::Text("%+.1f cm (mount %.2f m)", 1e2 * r.height_m, cam.mount.z_m);
    });
    for (int k : {static_cast<int>(PixelClass::kFloor), static_cast<int>(PixelClass::kObstacle),
                  static_cast<int>(PixelClass::kNegative)}) {
      const std::string name = std::string(kClassShort[k]) + " before/after";
      row(name.c_str(),
          [k](const Result& r, auto&) { ImGui::Text("%d / %d", r.before[k], r.after[k]); });
    }
    row("verdict", [](const Result& r, auto&) {
      ImGui::TextColored(r.pass ? ImVec4(0.5f, 1.0f, 0.5f, 1.0f) : ImVec4(1.0f, 0.4f, 0.4f, 1.0f),
                         "%s", r.verdict.c_str());
    });
    ImGui::EndTable();
  }
  ImGui::InputText("model file", &c->floor_model_path);
  if (ImGui::Button(w.pass() ? "Commit" : "Commit anyway")) actions->commit_floor = true;
  ImGui::SameLine();
  if (ImGui::Button("Discard")) w.Discard();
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
  if (ImGui::BeginTabBar("controls")) {
    if (ImGui::BeginTabItem("Run")) {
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
      // The simulated scene: choosing one restarts the sensors and the engine between cycles.
      auto scene_name = [](const std::string& path) {
        return path.empty() ? std::string("default (embedded)")
                            : std::filesystem::path(path).stem().string();
      };
      ImGui::BeginDisabled(!in.interactive);
      if (ImGui::BeginCombo("scene", scene_name(in.scene).c_str())) {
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
    if (ImGui::BeginTabItem("Processing")) {
      ImGui::BeginDisabled(!in.interactive);
      PresetSelector(in, c);
      const engine::ProcessingOptions* preset = c->preset_options ? &*c->preset_options : nullptr;
      if (preset != nullptr) {
        const size_t changed = DifferingOptions(c->edit, *preset).size();
        ImGui::TextDisabled("%zu option(s) differ from preset %s", changed, c->preset.c_str());
        ImGui::SameLine();
        if (ImGui::SmallButton("reset all")) ResetAll(*preset, &c->edit);
        ImGui::SameLine();
        if (ImGui::SmallButton("apply preset")) {
          ResetAll(*preset, &c->edit);
          actions.apply = c->edit;
        }
      }
      ProcessingWidgets(preset, &c->edit);
      if (ImGui::Button("Apply")) actions.apply = c->edit;
      ImGui::SameLine();
      if (ImGui::Button("Revert")) c->edit = in.engine_options;
      ImGui::SameLine();
      if (ImGui::Button("Save")) actions.save_options = true;
      ImGui::SameLine();
      if (ImGui::Button("Load")) actions.load_options = true;
      ImGui::InputText("file", &c->options_path);
      ImGui::EndDisabled();
      ImGui::EndTabItem();
    }
    if (c->wizard && ImGui::BeginTabItem("Floor calibration")) {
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
