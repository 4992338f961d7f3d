// Rolling plots of the last minute: cycle rate, latency, max speed and every step's time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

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

// A curve's vertical range: from zero (or the minimum, if below), with headroom over the maximum.
std::pair<float, float> CurveRange(const SeriesPercentiles& p) {
  const float lo = p.min < 0.0f ? p.min : 0.0f;
  return {lo, p.max > lo ? p.max * 1.1f : lo + 1.0f};
}

float Newest(const RollingSeries& series) {
  return series.size() > 0 ? series.value(series.size() - 1) : 0.0f;
}

// One plot: a title line with the newest value, a line with p50/p99 over the window (not over
// the curve), then the curve.
void Plot(const char* id, const char* title, const char* unit, const RollingSeries& series,
          float height) {
  const SeriesPercentiles p = series.Percentiles();
  ImGui::TextWrapped("%s %s %s", title, Sig3(Newest(series)).c_str(), unit);
  ImGui::TextDisabled("p50 %s  p99 %s", Sig3(p.p50).c_str(), Sig3(p.p99).c_str());
  const char* overlay = nullptr;
  const auto [lo, hi] = CurveRange(p);
  ImGui::PlotLines(id, SeriesValue, const_cast<RollingSeries*>(&series),
                   static_cast<int>(series.size()), 0, overlay, lo, hi,
                   ImVec2(ImGui::GetContentRegionAvail().x, height));
}

// The plots in the order drawn: the cycle's figures, then every step's time.
struct PlotEntry {
  std::string id, title;
  const char* unit;
  const RollingSeries* series;
};

std::vector<PlotEntry> Entries(const DashboardInput& in, const HistorySeries& h) {
  std::vector<PlotEntry> e = {{"##rate", "cycle rate", "Hz", &h.cycle_rate_hz},
                              {"##latency", "latency", "ms", &h.latency_ms},
                              {"##speed", "max speed", "m/s", &h.max_speed_mps}};
  for (int k = 0; k < static_cast<int>(h.step_us.size()); ++k) {
    e.push_back({"##step" + std::to_string(k),
                 k < static_cast<int>(in.step_names.size()) ? in.step_names[k] : "?", "us",
                 &h.step_us[k]});
  }
  return e;
}

// Where the plots do not fit the panel (17 of them in a 1280 x 720 window): one line each, the
// title, the newest value, the p99 and a line-high curve, in as many column groups as fit.
void CompactPlots(const std::vector<PlotEntry>& entries) {
  const ImGuiStyle& style = ImGui::GetStyle();
  // Each entry's texts once, and each column as wide as its widest text.
  struct Row {
    SeriesPercentiles p;
    std::string value, p99;
  };
  std::vector<Row> texts;
  float title_w = 0.0f, value_w = 0.0f, p99_w = 0.0f;
  for (const PlotEntry& e : entries) {
    Row t{e.series->Percentiles(), Sig3(Newest(*e.series)) + " " + e.unit, ""};
    t.p99 = "p99 " + Sig3(t.p.p99);
    title_w = std::max(title_w, ImGui::CalcTextSize(e.title.c_str()).x);
    value_w = std::max(value_w, ImGui::CalcTextSize(t.value.c_str()).x);
    p99_w = std::max(p99_w, ImGui::CalcTextSize(t.p99.c_str()).x);
    texts.push_back(std::move(t));
  }
  const float curve_min = ImGui::CalcTextSize("000").x;
  const float group_w = title_w + value_w + p99_w + curve_min + 4.0f * style.CellPadding.x * 2.0f;
  const float avail = ImGui::GetContentRegionAvail().x;
  const int groups = std::clamp(static_cast<int>(avail / group_w), 1, 3);
  const int rows = (static_cast<int>(entries.size()) + groups - 1) / groups;
  // Rows without vertical padding or spacing, the curves without a frame's padding (which would
  // also push the row's text down): 9 lines fill a 1280 x 720 window's panel.
  ImGui::PushStyleVar(ImGuiStyleVar_CellPadding, ImVec2(style.CellPadding.x, 0.0f));
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(style.ItemSpacing.x, 0.0f));
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(style.FramePadding.x, 0.0f));
  if (!ImGui::BeginTable("plots", 4 * groups, ImGuiTableFlags_SizingFixedFit)) {
    ImGui::PopStyleVar(3);
    return;
  }
  for (int g = 0; g < groups; ++g) {
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, title_w);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, value_w);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, p99_w);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthStretch);
  }
  const float height = ImGui::GetTextLineHeight();
  for (int r = 0; r < rows; ++r) {
    ImGui::TableNextRow();
    for (int g = 0; g < groups; ++g) {
      const size_t k = static_cast<size_t>(g * rows + r);  // down each group, then across
      if (k >= entries.size()) break;
      const PlotEntry& e = entries[k];
      const Row& t = texts[k];
      ImGui::TableSetColumnIndex(4 * g);
      ImGui::TextUnformatted(e.title.c_str());
      ImGui::TableSetColumnIndex(4 * g + 1);
      ImGui::TextUnformatted(t.value.c_str());
      ImGui::TableSetColumnIndex(4 * g + 2);
      ImGui::TextDisabled("%s", t.p99.c_str());
      ImGui::TableSetColumnIndex(4 * g + 3);
      const auto [lo, hi] = CurveRange(t.p);
      ImGui::PlotLines(e.id.c_str(), SeriesValue, const_cast<RollingSeries*>(e.series),
                       static_cast<int>(e.series->size()), 0, nullptr, lo, hi,
                       ImVec2(ImGui::GetContentRegionAvail().x, height));
    }
  }
  ImGui::EndTable();
  ImGui::PopStyleVar(3);
}

}  // namespace

void DrawPlotsPanel(const DashboardInput& in, const MonitorHistory& history) {
  const HistorySeries* h = history.series();
  if (h == nullptr) {
    ImGui::TextUnformatted("waiting for the first cycle");
    return;
  }
  const float height = ImGui::GetTextLineHeight() * 1.6f;
  const std::vector<PlotEntry> entries = Entries(in, *h);
  // Three to a row, each two text lines over its curve; where that does not fit, the compact
  // table.
  const ImGuiStyle& style = ImGui::GetStyle();
  const float cell_h = 2.0f * ImGui::GetTextLineHeightWithSpacing() + height + style.ItemSpacing.y +
                       2.0f * style.CellPadding.y;
  const int rows = (static_cast<int>(entries.size()) + 2) / 3;
  if (rows * cell_h > ImGui::GetContentRegionAvail().y) {
    CompactPlots(entries);
    return;
  }
  if (ImGui::BeginTable("plots", 3, ImGuiTableFlags_SizingStretchSame)) {
    for (const PlotEntry& e : entries) {
      ImGui::TableNextColumn();
      Plot(e.id.c_str(), e.title.c_str(), e.unit, *e.series, height);
    }
    ImGui::EndTable();
  }
}

}  // namespace tofguard::monitor
