// Text the dashboard drew cut, read from a frame's draw data after ImGui::Render(): a glyph
// reaching over the edge of the rectangle it is clipped to (a label wider than its cell or
// window), or ImGui's ellipsis, three dots drawn where a label was shortened to fit (table
// headers, tabs). For the test that nothing is truncated at the supported window sizes.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

struct ImDrawData;
struct ImFontAtlas;

namespace tofguard::monitor {

struct CutText {
  std::string window;  // the ImGui window that drew it
  cv::Rect2f where;    // the glyph(s), display pixels
  bool ellipsis = false;
  unsigned codepoint = 0;  // the glyph's, 0 when ImGui trimmed its left side
};

// `fonts`: the atlas the frame drew with (ImGui::GetIO().Fonts), every font of it.
std::vector<CutText> FindCutText(const ImDrawData& data, const ImFontAtlas& fonts);

}  // namespace tofguard::monitor
