// How the sensors and the engine are doing.
#include <algorithm>
#include <cmath>

#include "monitor/panels.h"

namespace tofguard::monitor {

namespace {

const ImVec4 kRed(1.0f, 0.35f, 0.35f, 1.0f);
const ImVec4 kAmber(1.0f, 0.75f, 0.3f, 1.0f);

ImVec4 StateColour(SourceState state) {
  switch (state) {
    case SourceState::kOk:
      return ImGui::GetStyleColorVec4(ImGuiCol_Text);
    case SourceState::kRefused:
      return kAmber;
    case SourceState::kStale:
      return kRed;
  }
  return kRed;
}

}  // namespace

void DrawHealthPanel(const DashboardInput& in, const HealthModel& health) {
  const robot::CycleSnapshot& s = *in.snapshot;
  if (!s.valid) {
    ImGui::TextUnformatted("waiting for the first cycle");
    return;
  }
  if (ImGui::BeginTable("sources", 5,
                        ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"source", "age ms", "Hz / of", "drops", "state"}) {
      ImGui::TableSetupColumn(h);
    }
    ImGui::TableHeadersRow();
    const int cameras = static_cast<int>(in.config->cameras.size());
    for (int i = 0; i <= robot::kLaserSource; ++i) {
      const bool camera = i < robot::kLaserSource;
      if (camera && i >= cameras) continue;
      const SourceStatus& h = health.sources[i];
      const ImVec4 colour = StateColour(h.state);
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      const Rgba swatch = h.state == SourceState::kStale ? kStaleColor
                          : camera                       ? CameraColor(i)
                                                         : kLaserColor;
      Swatch(swatch, camera ? in.config->cameras[i].name.c_str() : in.config->laser.name.c_str());
      ImGui::TableSetColumnIndex(1);
      if (h.ever_delivered) {
        ImGui::TextColored(colour, "%.0f", h.age_s * 1e3);
      } else {
        ImGui::TextColored(colour, "never");
      }
      ImGui::TableSetColumnIndex(2);
      ImGui::Text("%.1f / %.1f", h.rate_hz, h.expected_rate_hz);
      ImGui::TableSetColumnIndex(3);
      ImGui::TextColored(h.drops > 0 ? kRed : ImGui::GetStyleColorVec4(ImGuiCol_Text), "%llu",
                         static_cast<unsigned long long>(h.drops));
      ImGui::TableSetColumnIndex(4);
      ImGui::TextColored(colour, "%s", SourceStateName(h.state));
    }
    ImGui::EndTable();
  }
  // Why each source out is out, wrapped under the table (a table cell would cut it).
  const int cameras = static_cast<int>(in.config->cameras.size());
  for (int i = 0; i <= robot::kLaserSource; ++i) {
    const bool camera = i < robot::kLaserSource;
    if ((camera && i >= cameras) || health.sources[i].reason.empty()) continue;
    ImGui::PushStyleColor(ImGuiCol_Text, StateColour(health.sources[i].state));
    ImGui::TextWrapped("%s: %s",
                       camera ? in.config->cameras[i].name.c_str() : in.config->laser.name.c_str(),
                       health.sources[i].reason.c_str());
    ImGui::PopStyleColor();
  }
  if (health.degraded) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    ImGui::TextWrapped("scan DEGRADED: %d source(s) out, %d beam(s) blocked", health.sources_out,
                       health.degraded_beams);
    ImGui::PopStyleColor();
  } else {
    ImGui::TextUnformatted("scan complete: every source in");
  }
  ImGui::Text("cycle %llu, %.1f Hz, dropped %llu", static_cast<unsigned long long>(s.cycle),
              s.cycle_rate_hz, static_cast<unsigned long long>(in.engine_dropped));
  ImGui::Text("latency p50 %.1f ms, p99 %.1f ms", in.latency.p50_s * 1e3, in.latency.p99_s * 1e3);
  ImGui::Text("this scan %.1f ms, reaction %.0f ms", s.latency_s * 1e3,
              s.scan.reaction_time_s * 1e3);
  ImGui::TextColored(health.degraded ? kRed : ImGui::GetStyleColorVec4(ImGuiCol_Text),
                     "max safe speed %.2f m/s", health.max_speed_mps);
  float nearest = kInf;
  for (float r : s.scan.range_m) nearest = std::min(nearest, r);
  ImGui::Text("nearest %s", Metres(nearest, 2).c_str());
  if (in.finished) {
    ImGui::TextColored(kAmber, "run finished");
  } else if (in.paused) {
    ImGui::TextColored(kAmber, "paused");
  }
}

}  // namespace tofguard::monitor
