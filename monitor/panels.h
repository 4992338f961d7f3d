// The dashboard's panels, one free function each, and the few drawing helpers they share.
// Internal to monitor/: DrawDashboard() lays them out.
#pragma once

#include <imgui.h>

#include <opencv2/core.hpp>

#include "monitor/colormap.h"
#include "monitor/dashboard.h"
#include "monitor/source_health.h"

namespace tofguard::monitor {

// A fixed ImGui window at `rect` (not movable, resizable or collapsible); always pair with
// ImGui::End().
void BeginPanel(const char* title, const cv::Rect2f& rect);

ImU32 ToU32(Rgba c, float alpha = 1.0f);
// ImGui::SameLine() when a button labelled `label` still fits on the line, else nothing (the
// button goes on the next line rather than past the window's edge).
void SameLineIfFits(const char* label);
// A filled square of the line's height followed by a label, on the current line.
void Swatch(Rgba c, const char* label);
// A text that fits a fixed number of decimals or says what is missing ("-" for NaN, "none" for
// +inf), with a unit.
std::string Metres(float m, int decimals = 3);

// Camera `camera`'s depth, dL and classification images with its stats; records where the
// images went and which pixel the mouse is over or was clicked.
void DrawCameraPanel(int camera, const DashboardInput& input, const CameraTextures& textures,
                     ViewState* view);
// The colour legends (always visible) and the read-out of the hovered or pinned pixel.
void DrawLegendPanel(const DashboardInput& input, const ViewState& view);
// The robot frame from above: grid, range rings, footprint, laser points, the cameras' beams,
// the merged scan by winning source, the detection distance and the simulator's hazards.
// A source that is not in use (refused or stale) has its points in kStaleColor, and so have
// the merged scan's blocked placeholders.
// The classified points in 3D with the footprint and the virtual scan; drag orbits.
void Draw3dPanel(const DashboardInput& input, ViewState* view);
void DrawTopDownPanel(const DashboardInput& input, ViewState* view, const HealthModel& health);
// A drive's course from above (x forward to the right): the course map, the path so far (the
// truth and the odometry's), the robot now and every second, the camera detections and the
// remembered points, the waypoints and the contacts; its time, speed and verdict above.
void DrawDrivePanel(const DashboardInput& input, const GlTexture& course_map);
// Per source age, rate, drops and state with the reason; whether the scan is degraded; cycle
// rate, latency, max safe speed.
void DrawHealthPanel(const DashboardInput& input, const HealthModel& health);
// The status bar's one text (verdict, reasons, speed, preset and floor methods), its height
// wrapped to `width`, and the bar itself at `rect`.
std::string StatusBarText(const StatusSummary& status, const DashboardInput& input);
float StatusBarHeight(const std::string& text, float width);
void DrawStatusBar(const StatusSummary& status, const std::string& text, const cv::Rect2f& rect);
// Rolling plots with p50/p99: cycle rate, end-to-end latency, max speed, each step's time.
void DrawPlotsPanel(const DashboardInput& input, const MonitorHistory& history);
// Pause and step, display options, processing options (edit, apply, save, load).
DashboardActions DrawControlsPanel(const DashboardInput& input, ControlsState* controls,
                                   MonitorOptions* display);

}  // namespace tofguard::monitor
