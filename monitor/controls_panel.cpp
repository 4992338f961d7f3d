// Run controls: pause and step, how things are shown, and the processing options.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <string>

#include "monitor/panels.h"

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

void ProcessingWidgets(engine::ProcessingOptions* o) {
  using Kind = nodes::SmoothingOptions::Kind;
  int kind = static_cast<int>(o->smoothing.kind);
  const char* kinds[] = {"off", "mean", "gaussian", "median"};
  if (ImGui::Combo("smoothing", &kind, kinds, 4)) o->smoothing.kind = static_cast<Kind>(kind);
  int kernel_index = std::clamp((o->smoothing.kernel - 3) / 2, 0, 2);
  const char* kernels[] = {"3x3", "5x5", "7x7"};
  if (ImGui::Combo("kernel", &kernel_index, kernels, 3)) o->smoothing.kernel = 3 + 2 * kernel_index;
  // The floor test per camera, switched between cycles (the engine refuses "calibrated" for a
  // camera without a floor model, and says so).
  const char* methods[] = {"simple", "calibrated", "ransac", "slope"};
  for (int i = 0; i < engine::kCameraCount; ++i) {
    int method = static_cast<int>(o->floor_method[i]);
    const std::string label = std::string("floor test ") + (i == 0 ? "A" : "B");
    if (ImGui::Combo(label.c_str(), &method, methods, 4)) {
      o->floor_method[i] = static_cast<nodes::FloorMethod>(method);
    }
  }
  SliderDouble("dL threshold", &o->uncertainty.threshold_m, 0.05, 1.0, "%.2f m");
  SliderDouble("floor threshold", &o->floor.threshold, nodes::FloorOptions::kMinThreshold, 0.3,
               "%.3f");
  SliderDouble("drop thr. unreliable", &o->floor.unreliable_negative_threshold, 0.05, 0.5, "%.2f");
  SliderDouble("RANSAC band", &o->ransac.inlier_distance_m, 0.002, 0.05, "%.3f m");
  SliderDouble("max height", &o->projection.max_height_m, 0.05, 2.0, "%.2f m");
  SliderDouble("detection dist.", &o->speed.detection_distance_m, 0.05, 1.0, "%.2f m");
  SliderDouble("deceleration", &o->speed.deceleration_mps2, 0.1, 3.0, "%.2f m/s2");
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
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Processing")) {
      ImGui::BeginDisabled(!in.interactive);
      ProcessingWidgets(&c->edit);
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
