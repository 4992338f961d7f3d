// The Dear ImGui context that the window and the off-screen snapshot share, with the same
// font, style and OpenGL 3 renderer, so that both look alike. One per process at a time.
#pragma once

namespace tofguard::monitor {

class GuiContext {
 public:
  // Creates the ImGui context and its OpenGL 3 renderer; needs a current OpenGL 3.3 core
  // context, which must stay current until destruction. Throws std::runtime_error.
  GuiContext();
  ~GuiContext();
  GuiContext(const GuiContext&) = delete;
  GuiContext& operator=(const GuiContext&) = delete;
};

}  // namespace tofguard::monitor
