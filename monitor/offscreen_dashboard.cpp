#include "monitor/offscreen_dashboard.h"

#include <imgui.h>

#include <cfloat>

#include <backends/imgui_impl_opengl3.h>

#include "monitor/gl_util.h"

namespace tofguard::monitor {

OffscreenDashboard::OffscreenDashboard(cv::Size size, const MonitorOptions& display)
    : context_(size.width, size.height) {
  state_.view.display = display;
}

cv::Mat OffscreenDashboard::Render(const DashboardInput& input, int frames,
                                   std::optional<cv::Point2f> mouse, float wheel) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize =
      ImVec2(static_cast<float>(context_.width()), static_cast<float>(context_.height()));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  io.DeltaTime = 1.0f / 30.0f;
  io.MousePos = mouse ? ImVec2(mouse->x, mouse->y) : ImVec2(-FLT_MAX, -FLT_MAX);
  for (int f = 0; f < frames; ++f) {
    io.MouseWheel = f == 0 ? wheel : 0.0f;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    DrawDashboard(input, &state_);
    ImGui::Render();
    ClearFramebuffer(context_.width(), context_.height());
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  return context_.Read();
}

}  // namespace tofguard::monitor
