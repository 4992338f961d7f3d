// The colour keys, always visible, and the read-out of one pixel.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "monitor/panels.h"
#include "monitor/pixel_readout.h"

namespace tofguard::monitor {

namespace {

// A horizontal colour bar of `width` over [lo, hi] metres with labelled ticks every `step`.
template <typename RampFn>
void ColourBar(RampFn ramp, double lo, double hi, double step, float width) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float bar_h = ImGui::GetTextLineHeight();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float x0 = p.x + 4.0f;  // room for the first label
  constexpr int kSegments = 128;
  for (int i = 0; i < kSegments; ++i) {
    const float a = x0 + width * i / kSegments;
    const float b = x0 + width * (i + 1) / kSegments;
    dl->AddRectFilled(ImVec2(a, p.y), ImVec2(b + 0.5f, p.y + bar_h),
                      ToU32(ramp((i + 0.5) / kSegments)));
  }
  dl->AddRect(ImVec2(x0, p.y), ImVec2(x0 + width, p.y + bar_h), IM_COL32(200, 200, 200, 255));
  const int ticks = static_cast<int>(std::floor((hi - lo) / step + 1e-6));
  for (int i = 0; i <= ticks; ++i) {
    const double value = lo + i * step;
    const float x = x0 + static_cast<float>((value - lo) / (hi - lo)) * width;
    dl->AddLine(ImVec2(x, p.y + bar_h), ImVec2(x, p.y + bar_h + 4.0f),
                IM_COL32(220, 220, 220, 255));
    // As many decimals as the step has, trailing zeros dropped: 1.25, not 1.2; 1, not 1.00.
    char label[16];
    const int decimals =
        step < 0.1 ? 2 : (std::abs(step * 10.0 - std::round(step * 10.0)) > 1e-9 ? 2 : 1);
    std::snprintf(label, sizeof(label), "%.*f", decimals, value);
    for (char* end = label + std::strlen(label) - 1; end > label && std::strchr(label, '.');) {
      if (*end != '0' && *end != '.') break;
      const bool dot = *end == '.';
      *end-- = '\0';
      if (dot) break;
    }
    const float tw = ImGui::CalcTextSize(label).x;
    dl->AddText(ImVec2(std::clamp(x - tw * 0.5f, p.x, x0 + width - tw + 8.0f), p.y + bar_h + 4.0f),
                IM_COL32(230, 230, 230, 255), label);
  }
  dl->AddText(ImVec2(x0 + width + 6.0f, p.y), IM_COL32(230, 230, 230, 255), "m");
  ImGui::Dummy(ImVec2(width + 24.0f, bar_h * 2.0f + 6.0f));
}

double TickStep(double span) {
  for (double step : {0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) {
    if (span / step <= 6.0) return step;
  }
  return 20.0;
}

void DrawLegends(const DashboardInput& in, const ViewState& view, float width) {
  const MonitorOptions& d = view.display;
  const float bar_w = std::max(80.0f, width - 40.0f);
  if (d.first_image == FirstImage::kAmplitude) {
    ImGui::TextWrapped("Amplitude, grey on a log scale: black %.*f, white %.*f raw units",
                       d.amplitude_min < 1.0 ? 3 : 0, d.amplitude_min,
                       d.amplitude_max < 1.0 ? 3 : 0, d.amplitude_max);
  } else {
    ImGui::Text("Depth, fixed range %.2f to %.2f m (clamped)", d.depth_min_m, d.depth_max_m);
    const Ramp ramp = static_cast<Ramp>(d.depth_colormap);
    ColourBar([ramp](double t) { return RampAt(ramp, t); }, d.depth_min_m, d.depth_max_m,
              TickStep(d.depth_max_m - d.depth_min_m), bar_w);
  }
  Swatch(kNoReadingColor, "no reading");
  const double threshold = in.snapshot->valid ? in.snapshot->options.uncertainty.threshold_m
                                              : in.engine_options.uncertainty.threshold_m;
  ImGui::Text("dL, 0 to the threshold %.2f m", threshold);
  ColourBar(ViridisAt, 0.0, threshold, TickStep(threshold), bar_w);
  char unreliable[64];
  std::snprintf(unreliable, sizeof(unreliable), "dL > %.2f m: unreliable", threshold);
  Swatch(kUnreliableColor, unreliable);
  ImGui::SameLine();
  Swatch(kNoReadingColor, "no reading");
  ImGui::Text("Classes over depth at %.0f %%; a drop is a virtual obstacle",
              d.class_opacity * 100.0);
  for (uint8_t k :
       {static_cast<uint8_t>(PixelClass::kFloor), static_cast<uint8_t>(PixelClass::kObstacle),
        static_cast<uint8_t>(PixelClass::kNegative), static_cast<uint8_t>(PixelClass::kUnreliable),
        static_cast<uint8_t>(PixelClass::kNoReturn)}) {
    Swatch(ClassColor(k), ClassName(k));
    if (k != static_cast<uint8_t>(PixelClass::kNoReturn)) ImGui::SameLine();
  }
}

void DrawReadout(const DashboardInput& in, const ViewState& view) {
  const std::optional<PixelRef> ref = view.hovered ? view.hovered : view.pinned;
  if (!ref) {
    ImGui::TextWrapped("Hover over a camera image for a read-out of that pixel; click to pin it.");
    return;
  }
  const std::optional<PixelReadout> p = ReadPixel(
      *in.snapshot, in.robot->cameras[ref->camera].geometry, ref->camera, ref->uv.x, ref->uv.y);
  if (!p) {
    ImGui::TextUnformatted("no data for this pixel");
    return;
  }
  ImGui::Text("%s camera, u %d, v %d%s", in.config->cameras[p->camera].name.c_str(), p->u, p->v,
              !view.hovered && view.pinned ? " (pinned)" : "");
  ImGui::Text("distance %s", Metres(p->distance_m).c_str());
  ImGui::Text("smoothed %s", Metres(p->smoothed_m).c_str());
  ImGui::Text("amplitude %.1f", p->amplitude);
  ImGui::Text("intensity %.1f", p->intensity);
  ImGui::Text("dL %s", Metres(p->dl_m).c_str());
  ImGui::Text("expected floor %s", Metres(p->floor_range_m).c_str());
  Swatch(ClassColor(p->pixel_class), ClassName(p->pixel_class));
  if (std::isfinite(p->point_m.x())) {
    ImGui::Text("robot xyz %.3f, %.3f, %.3f m", p->point_m.x(), p->point_m.y(), p->point_m.z());
  } else {
    ImGui::TextUnformatted("robot xyz -");
  }
}

}  // namespace

void DrawLegendPanel(const DashboardInput& in, const ViewState& view) {
  if (!ImGui::BeginTable("legend_readout", 2, ImGuiTableFlags_SizingStretchProp)) return;
  ImGui::TableSetupColumn("legends", ImGuiTableColumnFlags_WidthStretch, 0.6f);
  ImGui::TableSetupColumn("readout", ImGuiTableColumnFlags_WidthStretch, 0.4f);
  ImGui::TableNextRow();
  ImGui::TableSetColumnIndex(0);
  DrawLegends(in, view, ImGui::GetContentRegionAvail().x);
  ImGui::TableSetColumnIndex(1);
  DrawReadout(in, view);
  ImGui::EndTable();
}

}  // namespace tofguard::monitor
