// Text the dashboard drew cut, read from a frame's draw data after ImGui::Render(): a glyph
// reaching over the edge of the rectangle it is clipped to (a label wider than its cell or
// window), or ImGui's ellipsis, three dots drawn where a label was shortened to fit (table
// headers, tabs). For the test that nothing is truncated at the supported window sizes.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

struct ImDrawData;
struct ImFont;

namespace tofguard::monitor {

struct CutText {
  std::string window;  // the ImGui window that drew it
  cv::Rect2f where;    // the glyph(s), display pixels
  bool ellipsis = false;
};

std::vector<CutText> FindCutText(const ImDrawData& data, const ImFont& font);

}  // namespace tofguard::monitor
