// Rolling plots of the last minute: cycle rate, latency, max speed and every step's time.
#include <cmath>
#include <cstdio>
#include <string>

#include "monitor/panels.h"

namespace tofguard::monitor {

namespace {

float SeriesValue(void* data, int i) {
  return static_cast<const RollingSeries*>(data)->value(static_cast<size_t>(i));
}

// Three significant digits in fixed notation (no "1.56e+03").
std::string Sig3(float v) {
  char s[32];
  const float a = std::fabs(v);
  std::snprintf(s, sizeof s,
                a >= 100.0f  ? "%.0f"
                : a >= 10.0f ? "%.1f"
                : a >= 1.0f  ? "%.2f"
                             : "%.3f",
                static_cast<double>(v));
  return s;
}

// One plot: a title line with the newest value, a line with p50/p99 over the window (not over
// the curve), then the curve.
void Plot(const char* id, const char* title, const char* unit, const RollingSeries& series,
          float height) {
  const SeriesPercentiles p = series.Percentiles();
  const float now = series.size() > 0 ? series.value(series.size() - 1) : 0.0f;
  ImGui::TextWrapped("%s %s %s", title, Sig3(now).c_str(), unit);
  ImGui::TextDisabled("p50 %s  p99 %s", Sig3(p.p50).c_str(), Sig3(p.p99).c_str());
  const char* overlay = nullptr;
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
  const float height = ImGui::GetTextLineHeight() * 1.6f;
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
