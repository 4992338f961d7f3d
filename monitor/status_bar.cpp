// The status bar across the top of the dashboard: the verdict on the scan the planner gets, the
// reason per source out, the governed speed, and what made the picture (the config's preset and
// each camera's floor method), wrapped to the window's width so that nothing is cut.
#include <imgui.h>

#include <algorithm>

#include "monitor/panels.h"
#include "nodes/floor_classifier.h"

namespace tofguard::monitor {

namespace {

constexpr float kPadding = 6.0f;

ImVec4 VerdictColour(ScanVerdict verdict) {
  switch (verdict) {
    case ScanVerdict::kOk:
      return ImVec4(0.10f, 0.35f, 0.15f, 1.0f);
    case ScanVerdict::kDegraded:
      return ImVec4(0.55f, 0.38f, 0.0f, 1.0f);
    case ScanVerdict::kStop:
    case ScanVerdict::kNoData:
      return ImVec4(0.65f, 0.08f, 0.08f, 1.0f);
  }
  return ImVec4(0.65f, 0.08f, 0.08f, 1.0f);
}

}  // namespace

std::string StatusBarText(const StatusSummary& status, const DashboardInput& in) {
  std::string text = status.headline;
  for (const std::string& r : status.reasons) text += "  |  " + r;
  if (!status.speed.empty()) text += "  |  " + status.speed;
  const engine::RobotConfig& config = *in.config;
  std::string methods;
  const engine::ProcessingOptions& options =
      in.snapshot->valid ? in.snapshot->options : in.engine_options;
  for (size_t c = 0; c < config.cameras.size() && c < options.floor_method.size(); ++c) {
    methods += (c ? ", " : "") + config.cameras[c].name + " " +
               nodes::FloorMethodName(options.floor_method[c]);
  }
  text += "  |  preset " + (config.preset.empty() ? std::string("none") : config.preset) +
          ", floor " + methods;
  return text;
}

float StatusBarHeight(const std::string& text, float width) {
  const float wrap = width - 2.0f * kPadding;
  // Never below ImGui's smallest window, which the bar would keep and lay over the panels.
  return std::max(ImGui::CalcTextSize(text.c_str(), nullptr, false, wrap).y + 2.0f * kPadding,
                  ImGui::GetStyle().WindowMinSize.y);
}

void DrawStatusBar(const StatusSummary& status, const std::string& text, const cv::Rect2f& rect) {
  ImGui::SetNextWindowPos(ImVec2(rect.x, rect.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(rect.width, rect.height), ImGuiCond_Always);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, VerdictColour(status.verdict));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(kPadding, kPadding));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
  ImGui::Begin("###status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoScrollbar);
  ImGui::PushTextWrapPos(rect.width - kPadding);
  ImGui::TextUnformatted(text.c_str());
  ImGui::PopTextWrapPos();
  ImGui::End();
  ImGui::PopStyleVar(2);
  ImGui::PopStyleColor();
}

}  // namespace tofguard::monitor
