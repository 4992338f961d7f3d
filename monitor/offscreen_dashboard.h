// The dashboard rendered with no display at all, for `tofguard snapshot` and the tests: an
// OffscreenContext, the GuiContext and the dashboard's state. One at a time per process (Dear
// ImGui has one current context).
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "monitor/dashboard.h"
#include "monitor/gui_context.h"
#include "monitor/offscreen.h"

namespace tofguard::monitor {

class OffscreenDashboard {
 public:
  // Throws std::runtime_error if no off-screen OpenGL 3.3 context can be made.
  OffscreenDashboard(cv::Size size, const MonitorOptions& display);

  // Draws `frames` dashboard frames for `input` (the first lays out, later ones are settled)
  // with the mouse at `mouse` (display pixels; none = no mouse) and returns the last as 8-bit
  // BGR, top row first. `wheel` is the mouse wheel's turn in the first frame (notches, + away).
  cv::Mat Render(const DashboardInput& input, int frames = 2,
                 std::optional<cv::Point2f> mouse = std::nullopt, float wheel = 0.0f);
  // The state after the last Render(): where the images were drawn, the display options.
  DashboardState& state() { return state_; }

 private:
  // Destroyed in reverse: the textures while the GL context still exists.
  OffscreenContext context_;
  GuiContext gui_;
  DashboardState state_;
};

}  // namespace tofguard::monitor
