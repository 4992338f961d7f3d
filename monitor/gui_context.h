// The Dear ImGui context that the window and the off-screen snapshot share, with the same
// font, style and OpenGL 3 renderer, so that both look alike. One per process at a time.
#pragma once

struct ImFont;

namespace tofguard::monitor {

// The font a dashboard of `width` x `height` display pixels draws with: 15 px at 1280x720, 12 px
// below 0.85 of that (in the smaller ratio), 19 px above 1.3 of it. Needs a GuiContext.
ImFont* DashboardFont(float width, float height);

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
