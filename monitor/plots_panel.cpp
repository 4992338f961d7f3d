// Rolling plots of the last minute: cycle rate, latency, max speed and every step's time.
#include <cstdio>
#include <string>

#include "monitor/panels.h"

namespace tofguard::monitor {

namespace {

float SeriesValue(void* data, int i) {
  return static_cast<const RollingSeries*>(data)->value(static_cast<size_t>(i));
}

// One plot: a title line with the newest value and p50/p99 over the window, then the curve.
void Plot(const char* id, const char* title, const char* unit, const RollingSeries& series,
          float height) {
  const SeriesPercentiles p = series.Percentiles();
  const float now = series.size() > 0 ? series.value(series.size() - 1) : 0.0f;
  ImGui::Text("%s %.3g %s", title, now, unit);
  char overlay[64];
  std::snprintf(overlay, sizeof(overlay), "p50 %.3g  p99 %.3g", p.p50, p.p99);
  // From zero (or the minimum, if below), with headroom over the maximum.
  const float lo = p.min < 0.0f ? p.min : 0.0f;
  const float hi = p.max > lo ? p.max * 1.1f : lo + 1.0f;
  ImGui::PlotLines(id, SeriesValue, const_cast<RollingSeries*>(&series),
                   static_cast<int>(series.size()), 0, overlay, lo, hi,
                   ImVec2(ImGui::GetContentRegionAvail().x, height));
}

}  // namespace

void DrawPlotsPanel(const DashboardInput& in, const MonitorHistory& history) {
  const HistorySeries* h = history.series();
  if (h == nullptr) {
    ImGui::TextUnformatted("waiting for the first cycle");
    return;
  }
  const float height = ImGui::GetTextLineHeight() * 2.2f;
  ImGui::TextDisabled("last %.0f s (%zu cycles)", h->latency_ms.span_s(), h->latency_ms.size());
  if (ImGui::BeginTable("plots", 3, ImGuiTableFlags_SizingStretchSame)) {
    ImGui::TableNextColumn();
    Plot("##rate", "cycle rate", "Hz", h->cycle_rate_hz, height);
    ImGui::TableNextColumn();
    Plot("##latency", "latency", "ms", h->latency_ms, height);
    ImGui::TableNextColumn();
    Plot("##speed", "max speed", "m/s", h->max_speed_mps, height);
    for (int k = 0; k < static_cast<int>(h->step_us.size()); ++k) {
      ImGui::TableNextColumn();
      const std::string id = "##step" + std::to_string(k);
      const char* name =
          k < static_cast<int>(in.step_names.size()) ? in.step_names[k].c_str() : "?";
      Plot(id.c_str(), name, "us", h->step_us[k], height);
    }
    ImGui::EndTable();
  }
}

}  // namespace tofguard::monitor
