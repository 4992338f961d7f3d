// An OpenGL 3.3 core context with no display at all (EGL on Mesa's surfaceless platform)
// rendering into a framebuffer object of a fixed size, for snapshots and tests.
#pragma once

#include <opencv2/core.hpp>

namespace tofguard::monitor {

class OffscreenContext {
 public:
  // Creates the context, makes it current on this thread and binds a width x height colour
  // framebuffer. Throws std::runtime_error naming the EGL or OpenGL step that failed.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // The framebuffer as 8-bit BGR, top row first.
  cv::Mat Read() const;

 private:
  int width_;
  int height_;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  unsigned framebuffer_ = 0;
  unsigned colour_ = 0;
};

}  // namespace tofguard::monitor
