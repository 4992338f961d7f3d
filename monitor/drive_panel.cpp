// A closed-loop drive seen from above, in the course frame (x to the right, y up), as the
// drive's plot draws it (docs/drive.md), live.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "monitor/panels.h"

namespace tofguard::monitor {

namespace {

// Course metres to screen pixels: the course map's image placed at `p0`, scaled by `scale`.
struct MapCanvas {
  const robot::CourseArea* area = nullptr;
  ImVec2 p0;
  float scale = 1.0f;

  ImVec2 ToScreen(double x_m, double y_m) const {
    const cv::Point2d p = area->At(x_m, y_m);
    return ImVec2(p0.x + static_cast<float>(p.x) * scale, p0.y + static_cast<float>(p.y) * scale);
  }
  cv::Point2d ToMetres(ImVec2 s) const {
    const double px = (s.x - p0.x) / scale / area->px_per_m;
    const double py = (s.y - p0.y) / scale / area->px_per_m;
    return {area->x0 + px, area->y1 - py};
  }
};

void Outline(const MapCanvas& c, ImDrawList* dl, const Footprint& f, const hw::Pose2& pose,
             ImU32 colour, float thickness, ImU32 fill = 0) {
  const hw::Pose2 local[] = {{f.front_m, f.half_width_m, 0},
                             {f.front_m, -f.half_width_m, 0},
                             {-f.rear_m, -f.half_width_m, 0},
                             {-f.rear_m, f.half_width_m, 0}};
  ImVec2 corners[4];
  for (int k = 0; k < 4; ++k) {
    const hw::Pose2 w = hw::Compose(pose, local[k]);
    corners[k] = c.ToScreen(w.x_m, w.y_m);
  }
  if (fill != 0) dl->AddConvexPolyFilled(corners, 4, fill);
  dl->AddPolyline(corners, 4, colour, ImDrawFlags_Closed, thickness);
  const hw::Pose2 nose = hw::Compose(pose, {f.front_m, 0, 0});
  dl->AddLine(c.ToScreen(pose.x_m, pose.y_m), c.ToScreen(nose.x_m, nose.y_m), colour, thickness);
}

void Cross(ImDrawList* dl, ImVec2 p, float r, ImU32 colour, float thickness) {
  dl->AddLine(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), colour, thickness);
  dl->AddLine(ImVec2(p.x - r, p.y + r), ImVec2(p.x + r, p.y - r), colour, thickness);
}

}  // namespace

void DrawDrivePanel(const DashboardInput& in, const GlTexture& texture) {
  const robot::DriveResult& r = *in.drive;
  const CourseMap& map = *in.course_map;
  // Two lines: what runs, and where it stands or how it ended.
  const robot::DriveSample* now = r.samples.empty() ? nullptr : &r.samples.back();
  ImGui::Text("%s | %s%s | %.2f m/s | t %.1f of %.0f s | path %.2f m", r.course.c_str(),
              r.mode.c_str(), r.fault.empty() ? "" : (" | fault " + r.fault).c_str(), r.speed_mps,
              r.time_s, map.time_limit_s, r.path_m);
  if (r.finished) {
    const ImVec4 colour = r.passed ? ImVec4(0.45f, 0.9f, 0.45f, 1) : ImVec4(1, 0.35f, 0.35f, 1);
    ImGui::TextColored(colour, "%s: %s", r.passed ? "PASSED" : "FAILED", r.verdict.c_str());
  } else if (now != nullptr) {
    const ImVec4 colour =
        r.contacts.empty() ? ImVec4(0.85f, 0.85f, 0.85f, 1) : ImVec4(1, 0.35f, 0.35f, 1);
    ImGui::TextColored(colour, "%s | v %.2f m/s (governed %.2f), turn %.2f rad/s%s%s",
                       r.verdict.c_str(), now->v_mps, now->governed_mps, now->w_radps,
                       now->note.empty() ? "" : " | ", now->note.c_str());
  } else {
    ImGui::TextDisabled("waiting for the first cycle");
  }

  ImGui::TextDisabled(
      "dark: hazard  light: driven over  blue: drop  red: detection  orange: remembered  "
      "x: contact");

  // The map, as large as the panel allows at its own aspect.
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float iw = static_cast<float>(map.image.cols), ih = static_cast<float>(map.image.rows);
  if (iw < 1 || ih < 1 || avail.x < 10 || avail.y < 10) return;
  MapCanvas c;
  c.area = &map.area;
  c.scale = std::min(avail.x / iw, avail.y / ih);
  c.p0 = ImGui::GetCursorScreenPos();
  const ImVec2 size(iw * c.scale, ih * c.scale);
  ImGui::InvisibleButton("course", size);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(c.p0, ImVec2(c.p0.x + size.x, c.p0.y + size.y), true);
  dl->AddImage(texture.imgui_id(), c.p0, ImVec2(c.p0.x + size.x, c.p0.y + size.y));

  // Detections under the path, the path over them, the robot over all.
  for (const auto& p : r.detections) {
    dl->AddCircleFilled(c.ToScreen(p[0], p[1]), 1.5f, IM_COL32(220, 40, 40, 255));
  }
  for (const auto& p : r.remembered) {
    dl->AddCircleFilled(c.ToScreen(p[0], p[1]), 1.5f, IM_COL32(255, 150, 0, 255));
  }
  std::vector<ImVec2> truth, odometry;
  for (const robot::DriveSample& s : r.samples) {
    truth.push_back(c.ToScreen(s.pose.x_m, s.pose.y_m));
    odometry.push_back(c.ToScreen(s.odometry.x_m, s.odometry.y_m));
  }
  if (odometry.size() > 1) {
    dl->AddPolyline(odometry.data(), static_cast<int>(odometry.size()),
                    IM_COL32(150, 150, 150, 255), 0, 1.0f);
    dl->AddPolyline(truth.data(), static_cast<int>(truth.size()), IM_COL32(20, 20, 20, 255), 0,
                    2.0f);
  }
  for (size_t k = 0; k + 1 < r.samples.size(); k += 10) {
    Outline(c, dl, map.footprint, r.samples[k].pose, IM_COL32(60, 160, 60, 160), 1.0f);
  }
  for (size_t i = 0; i < map.waypoints.size(); ++i) {
    const ImVec2 p = c.ToScreen(map.waypoints[i].x_m, map.waypoints[i].y_m);
    dl->AddCircle(p, 6.0f, IM_COL32(0, 120, 200, 255), 0, 2.0f);
    if (i + 1 == map.waypoints.size()) {
      dl->AddText(ImVec2(p.x + 8, p.y - 7), IM_COL32(0, 120, 200, 255), "goal");
    }
  }
  if (now != nullptr) {
    Outline(c, dl, map.footprint, now->pose, IM_COL32(20, 110, 20, 255), 2.0f,
            IM_COL32(60, 200, 60, 90));
  }
  for (const robot::DriveContact& k : r.contacts) {
    const ImVec2 p = c.ToScreen(k.x_m, k.y_m);
    Cross(dl, p, 7.0f, IM_COL32(230, 0, 0, 255), 3.0f);
    // Short: contacts lie close together; the speed is in the verdict and the plot.
    char label[96];
    std::snprintf(label, sizeof(label), "%s (%s)", k.object.c_str(), k.where.c_str());
    dl->AddText(ImVec2(p.x + 9, p.y - 16), IM_COL32(200, 0, 0, 255), label);
  }
  dl->PopClipRect();
  if (hovered) {
    const cv::Point2d m = c.ToMetres(ImGui::GetIO().MousePos);
    ImGui::SetTooltip("course x %.2f m, y %.2f m (black line: true path, grey: odometry's)", m.x,
                      m.y);
  }
}

}  // namespace tofguard::monitor
