// How the sensors and the engine are doing.
#include <algorithm>
#include <cmath>

#include "monitor/panels.h"

namespace tofguard::monitor {

void DrawHealthPanel(const DashboardInput& in) {
  const engine::CycleSnapshot& s = *in.snapshot;
  if (!s.valid) {
    ImGui::TextUnformatted("waiting for the first cycle");
    return;
  }
  if (ImGui::BeginTable("sources", 5,
                        ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"source", "age ms", "rate Hz", "ok", "failed"}) {
      ImGui::TableSetupColumn(h);
    }
    ImGui::TableHeadersRow();
    for (int i = 0; i <= engine::kCameraCount; ++i) {
      const engine::SourceHealth& h = s.sources[i];
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      const Rgba colour = i < engine::kCameraCount ? CameraColor(i) : kLaserColor;
      Swatch(colour, i < engine::kCameraCount ? in.config->cameras[i].name.c_str()
                                              : in.config->laser.name.c_str());
      ImGui::TableSetColumnIndex(1);
      if (h.last_ok_wall_ns > 0) {
        ImGui::Text("%.0f", std::max<int64_t>(0, in.now_wall_ns - h.last_ok_wall_ns) * 1e-6);
      } else {
        ImGui::TextUnformatted("never");
      }
      ImGui::TableSetColumnIndex(2);
      ImGui::Text("%.1f", h.rate_hz);
      ImGui::TableSetColumnIndex(3);
      ImGui::Text("%llu", static_cast<unsigned long long>(h.delivered));
      ImGui::TableSetColumnIndex(4);
      if (h.failed > 0) {
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "%llu",
                           static_cast<unsigned long long>(h.failed));
      } else {
        ImGui::TextUnformatted("0");
      }
    }
    ImGui::EndTable();
  }
  ImGui::Text("cycle %llu, %.1f Hz, dropped %llu", static_cast<unsigned long long>(s.cycle),
              s.cycle_rate_hz, static_cast<unsigned long long>(in.engine_dropped));
  ImGui::Text("latency p50 %.1f ms, p99 %.1f ms", in.latency.p50_s * 1e3, in.latency.p99_s * 1e3);
  ImGui::Text("this scan %.1f ms, reaction %.0f ms", s.latency_s * 1e3,
              s.scan.reaction_time_s * 1e3);
  ImGui::Text("max safe speed %.2f m/s", s.scan.max_speed_mps);
  float nearest = kInf;
  for (float r : s.scan.range_m) nearest = std::min(nearest, r);
  ImGui::Text("nearest %s", Metres(nearest, 2).c_str());
  if (in.finished) {
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "run finished");
  } else if (in.paused) {
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "paused");
  }
}

}  // namespace tofguard::monitor
