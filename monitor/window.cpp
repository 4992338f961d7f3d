#include "monitor/window.h"

#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <opencv2/imgcodecs.hpp>

#include "core/yaml_reader.h"
#include "monitor/dashboard.h"
#include "monitor/gl_util.h"
#include "monitor/gui_context.h"

namespace tofguard::monitor {

namespace {

void OnGlfwError(int code, const char* description) {
  std::fprintf(stderr, "tofguard monitor: GLFW error %d: %s\n", code, description);
}

// glfwInit / glfwTerminate and the window, released in that order.
class GlfwWindow {
 public:
  GlfwWindow(cv::Size size, const char* title) {
    glfwSetErrorCallback(OnGlfwError);
    if (!glfwInit()) {
      throw std::runtime_error(
          "cannot open a window: no display (set DISPLAY, or run under xvfb-run -a)");
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(size.width, size.height, title, nullptr, nullptr);
    if (window_ == nullptr) {
      glfwTerminate();
      throw std::runtime_error("cannot open a window with an OpenGL 3.3 core context");
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
  }
  ~GlfwWindow() {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;
  GLFWwindow* get() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

// The GLFW platform backend of the current ImGui context.
class GlfwBackend {
 public:
  explicit GlfwBackend(GLFWwindow* window) { ImGui_ImplGlfw_InitForOpenGL(window, true); }
  ~GlfwBackend() { ImGui_ImplGlfw_Shutdown(); }
  GlfwBackend(const GlfwBackend&) = delete;
  GlfwBackend& operator=(const GlfwBackend&) = delete;
};

}  // namespace

int RunWindow(Session* session, EngineRunner* runner, const MonitorOptions& display,
              const WindowOptions& options) {
  WindowSource source;
  source.input = [session, runner] {
    DashboardInput input = session->Input(session->sink().Latest());
    input.interactive = true;
    input.paused = runner->paused();
    input.finished = runner->finished();
    return input;
  };
  source.carry_out = [session, runner](const DashboardActions& actions, ControlsState* controls) {
    CarryOut(actions, session, runner, controls);
  };
  source.stop = [runner] { runner->Stop(); };
  return RunWindow(source, display, options);
}

int RunWindow(const WindowSource& source, const MonitorOptions& display,
              const WindowOptions& options, const std::string& title) {
  GlfwWindow window(options.size, title.c_str());
  GuiContext gui;
  GlfwBackend backend(window.get());
  DashboardState state;  // after the GL context: its textures go first
  state.view.display = display;
  cv::Mat screenshot;

  using Clock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options.fps));
  auto next_frame = Clock::now();
  uint64_t frames = 0;
  while (!glfwWindowShouldClose(window.get())) {
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const DashboardInput input = source.input();
    const DashboardActions actions = DrawDashboard(input, &state);
    ImGui::Render();
    int width = 0;
    int height = 0;
    glfwGetFramebufferSize(window.get(), &width, &height);
    ClearFramebuffer(width, height);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    ++frames;
    const bool last = options.frames > 0 && frames >= options.frames;
    // Every frame, so that the last one is there however the window closes.
    if (!options.screenshot_path.empty()) screenshot = ReadFramebufferBgr(width, height);
    glfwSwapBuffers(window.get());
    source.carry_out(actions, &state.controls);
    if (last) break;
    next_frame += period;
    const auto now = Clock::now();
    if (next_frame < now) next_frame = now;  // fell behind: do not try to catch up
    std::this_thread::sleep_until(next_frame);
  }
  source.stop();
  if (!options.screenshot_path.empty() && !screenshot.empty() &&
      !cv::imwrite(options.screenshot_path, screenshot, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    throw ConfigError(options.screenshot_path + ": cannot write the screenshot");
  }
  return 0;
}

}  // namespace tofguard::monitor
