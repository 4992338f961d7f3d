// The operator's window: GLFW, Dear ImGui and the dashboard in one flat loop, with the engine
// running beside it (EngineRunner). Closing the window ends the run.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "monitor/monitor_options.h"
#include "monitor/session.h"

namespace tofguard::monitor {

struct WindowOptions {
  cv::Size size{1280, 720};
  uint64_t frames = 0;          // close after this many GUI frames; 0 = when the operator does
  std::string screenshot_path;  // PNG of the last frame, written when the window closes
  double fps = 30.0;            // GUI frame rate; the engine runs at its own rate regardless
};

// What a window shows and who carries out the operator's actions: the engine in this process
// (a Session and its EngineRunner), or a robot over DDS (monitor --connect).
struct WindowSource {
  std::function<DashboardInput()> input;  // this frame's; its snapshot valid until the next call
  std::function<void(const DashboardActions&, ControlsState*)> carry_out;
  std::function<void()> stop;  // when the window closes
};

// Opens the window and runs until it is closed (or `frames` are drawn), then calls stop.
// Returns the exit status. Throws as the other overload.
int RunWindow(const WindowSource& source, const MonitorOptions& display,
              const WindowOptions& options, const std::string& title = "tofguard monitor");

// Opens the window and runs until it is closed (or `frames` are drawn), then stops the
// runner. Returns the exit status. Throws std::runtime_error if no window can be opened and
// ConfigError if the screenshot cannot be written.
int RunWindow(Session* session, EngineRunner* runner, const MonitorOptions& display,
              const WindowOptions& options);

}  // namespace tofguard::monitor
