#include "monitor/text_fit.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace tofguard::monitor {

namespace {

// A glyph's quad leaves its clip rectangle by more than this (glyph boxes carry a pixel of
// padding).
constexpr float kTolerancePx = 1.5f;

struct Quad {
  cv::Rect2f box;
};

}  // namespace

std::vector<CutText> FindCutText(const ImDrawData& data, const ImFontAtlas& fonts) {
  // A glyph's quad starts with its (U0, V0) corner: that is how a glyph is told from a shape
  // (shapes use the atlas's white pixel or its baked lines). A quad whose corner lies inside a
  // glyph's texture rectangle but not at its corner is a glyph ImGui cut to a clip rectangle on
  // the CPU (a button's or a cell's label).
  struct Glyph {
    const ImFontGlyph* glyph;
    float font_size;
  };
  std::map<std::pair<float, float>, Glyph> glyphs;
  for (const ImFont* font : fonts.Fonts) {
    for (const ImFontGlyph& g : font->Glyphs) glyphs[{g.U0, g.V0}] = {&g, font->FontSize};
  }
  auto inside_glyph = [&fonts](const ImVec2& uv) {
    for (const ImFont* font : fonts.Fonts) {
      for (const ImFontGlyph& g : font->Glyphs) {
        if (uv.x >= g.U0 && uv.x <= g.U1 && uv.y >= g.V0 && uv.y <= g.V1 && g.U1 > g.U0) {
          return true;
        }
      }
    }
    return false;
  };
  std::vector<CutText> cut;
  for (int l = 0; l < data.CmdListsCount; ++l) {
    const ImDrawList& list = *data.CmdLists[l];
    const std::string owner = list._OwnerName != nullptr ? list._OwnerName : "";
    for (const ImDrawCmd& cmd : list.CmdBuffer) {
      if (cmd.UserCallback != nullptr) continue;
      std::vector<Quad> dots;  // consecutive '.' glyphs of this command
      const ImDrawIdx* idx = list.IdxBuffer.Data + cmd.IdxOffset;
      const ImDrawVert* vtx = list.VtxBuffer.Data + cmd.VtxOffset;
      for (unsigned i = 0; i + 5 < cmd.ElemCount;) {
        const ImDrawVert& v0 = vtx[idx[i]];
        const auto g = glyphs.find({v0.uv.x, v0.uv.y});
        const bool whole = g != glyphs.end();
        if (!whole && !inside_glyph(v0.uv)) {
          i += 3;
          continue;
        }
        float x0 = v0.pos.x, y0 = v0.pos.y, x1 = v0.pos.x, y1 = v0.pos.y;
        for (unsigned k : {i + 1, i + 2, i + 5}) {
          x0 = std::min(x0, vtx[idx[k]].pos.x);
          y0 = std::min(y0, vtx[idx[k]].pos.y);
          x1 = std::max(x1, vtx[idx[k]].pos.x);
          y1 = std::max(y1, vtx[idx[k]].pos.y);
        }
        i += 6;
        const cv::Rect2f box(x0, y0, x1 - x0, y1 - y0);
        if (!whole) {
          cut.push_back({owner, box, false});
          dots.clear();
          continue;
        }
        const ImVec4& clip = cmd.ClipRect;
        const ImFontGlyph& glyph = *g->second.glyph;
        // Narrower than the glyph: cut on the right on the CPU; or partly outside its clip
        // rectangle (wholly outside is not drawn: a scrolled-away line, culled by ImGui).
        const bool trimmed =
            box.width < (glyph.X1 - glyph.X0) - 0.5f || box.height < (glyph.Y1 - glyph.Y0) - 0.5f;
        const bool inside_any = x1 > clip.x && x0 < clip.z && y1 > clip.y && y0 < clip.w;
        if (trimmed || (inside_any && (x0 < clip.x - kTolerancePx || x1 > clip.z + kTolerancePx))) {
          cut.push_back({owner, box, false, glyph.Codepoint});
        }
        // Three dots in a row closer than a space: ImGui's ellipsis.
        if (glyph.Codepoint == '.') {
          if (!dots.empty() && (std::abs(dots.back().box.y - y0) > 0.5f ||
                                x0 - dots.back().box.br().x > 0.5f * g->second.font_size)) {
            dots.clear();
          }
          dots.push_back({box});
          if (dots.size() == 3) {
            cut.push_back({owner, dots.front().box | box, true});
            dots.clear();
          }
        } else {
          dots.clear();
        }
      }
    }
  }
  return cut;
}

}  // namespace tofguard::monitor
