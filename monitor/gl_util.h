// The few OpenGL objects the monitor needs besides Dear ImGui's own: RGBA textures for the
// camera images and a read-back of the framebuffer for PNGs. Every call needs a current
// OpenGL 3.3 context, the same one for an object's whole life.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "monitor/colormap.h"

namespace tofguard::monitor {

// One RGBA image on the GPU, sampled nearest-neighbour so that every sensor pixel stays one
// flat colour however large it is drawn.
class GlTexture {
 public:
  GlTexture() = default;
  ~GlTexture();
  GlTexture(const GlTexture&) = delete;
  GlTexture& operator=(const GlTexture&) = delete;

  // Replaces the image (a continuous copy is made if `rgba` is not continuous).
  void Upload(const RgbaImage& rgba);
  // For ImGui::Image / ImDrawList::AddImage; 0 before the first Upload.
  void* imgui_id() const { return reinterpret_cast<void*>(static_cast<uintptr_t>(name_)); }
  bool empty() const { return name_ == 0; }

 private:
  unsigned name_ = 0;
  int width_ = 0;
  int height_ = 0;
};

// Sets the viewport to width x height and clears it to the dashboard's background.
void ClearFramebuffer(int width, int height);

// The currently bound read framebuffer's colour, width x height from the bottom left, as an
// 8-bit BGR image with the top row first (the layout cv::imwrite expects).
cv::Mat ReadFramebufferBgr(int width, int height);

}  // namespace tofguard::monitor
