#include "monitor/gui_context.h"

#include <imgui.h>

#include <filesystem>
#include <stdexcept>

#include <backends/imgui_impl_opengl3.h>

namespace tofguard::monitor {

namespace {

// Debian's fonts-dejavu-core; without it ImGui's built-in bitmap font is used.
constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr float kFontSizePx = 15.0f;

}  // namespace

GuiContext::GuiContext() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to remember between runs
  io.LogFilename = nullptr;
  std::error_code error;
  if (std::filesystem::exists(kFontPath, error)) {
    io.Fonts->AddFontFromFileTTF(kFontPath, kFontSizePx);
  } else {
    io.Fonts->AddFontDefault();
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

GuiContext::~GuiContext() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
}

}  // namespace tofguard::monitor
