#include "monitor/gui_context.h"

#include <imgui.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <backends/imgui_impl_opengl3.h>

namespace tofguard::monitor {

namespace {

// Debian's fonts-dejavu-core; without it ImGui's built-in bitmap font is used.
constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
// The default first, then the sizes for small and large windows (DashboardFont).
constexpr float kFontSizesPx[] = {15.0f, 12.0f, 19.0f};

}  // namespace

GuiContext::GuiContext() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to remember between runs
  io.LogFilename = nullptr;
  std::error_code error;
  for (const float size : kFontSizesPx) {
    if (std::filesystem::exists(kFontPath, error)) {
      io.Fonts->AddFontFromFileTTF(kFontPath, size);
    } else {
      ImFontConfig config;
      config.SizePixels = size;
      io.Fonts->AddFontDefault(&config);
    }
  }
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  style.WindowBorderSize = 1.0f;
  style.WindowPadding = ImVec2(6.0f, 4.0f);
  style.ItemSpacing = ImVec2(6.0f, 3.0f);
  if (!ImGui_ImplOpenGL3_Init("#version 330")) {
    ImGui::DestroyContext();
    throw std::runtime_error("Dear ImGui's OpenGL 3 renderer did not start");
  }
}

ImFont* DashboardFont(float width, float height) {
  ImFontAtlas& atlas = *ImGui::GetIO().Fonts;
  if (atlas.Fonts.Size < 3) return ImGui::GetFont();
  const float scale = std::min(width / 1280.0f, height / 720.0f);
  return atlas.Fonts[scale < 0.85f ? 1 : scale > 1.3f ? 2 : 0];
}

GuiContext::~GuiContext() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
}

}  // namespace tofguard::monitor
