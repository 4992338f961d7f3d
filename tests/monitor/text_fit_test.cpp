// No text of the dashboard is cut at the window sizes an operator uses, running and with both
// cameras refused (the fault an operator must be able to read): every glyph lies inside the
// rectangle it is clipped to, no label is shortened to an ellipsis, and every plot is in view.
#include "monitor/text_fit.h"

#include <imgui.h>
#include <imgui_internal.h>

#include <gtest/gtest.h>

#include "monitor/offscreen_dashboard.h"
#include "monitor/session.h"

namespace tofguard::monitor {
namespace {

std::string Describe(const std::vector<CutText>& cut) {
  std::string s;
  for (const CutText& c : cut) {
    char line[160];
    std::snprintf(line, sizeof line, "  %s at (%.0f, %.0f) %.0fx%.0f '%c'%s\n", c.window.c_str(),
                  c.where.x, c.where.y, c.where.width, c.where.height,
                  c.codepoint >= 32 && c.codepoint < 127 ? static_cast<char>(c.codepoint) : '?',
                  c.ellipsis ? " (ellipsis)" : "");
    s += line;
  }
  return s;
}

void ExpectNothingCut(const std::vector<std::string>& overrides) {
  robot::RunOptions run;
  run.realtime = false;
  run.overrides = overrides;
  Session session(run);
  ASSERT_EQ(session.Cycles()(6), 6u);
  for (const cv::Size size : {cv::Size(1280, 720), cv::Size(1920, 1080)}) {
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    OffscreenDashboard renderer(size, MonitorOptions());
    DashboardInput in = session.Input(session.sink().Latest());
    in.interactive = true;
    for (const ControlsTab tab :
         {ControlsTab::kRun, ControlsTab::kProcessing, ControlsTab::kFloorCalibration}) {
      SCOPED_TRACE("tab " + std::to_string(static_cast<int>(tab)));
      renderer.state().controls.select_tab = tab;
      renderer.Render(in, 3);
      if (tab == ControlsTab::kProcessing) {
        // An option the operator changed has a reset button after its label.
        renderer.state().controls.edit.floor.unreliable_negative_threshold += 0.05;
        renderer.Render(in, 2);
      }
      if (tab == ControlsTab::kFloorCalibration) {
        // The wizard's verdict table: calibrate on the next cycles, as its button does.
        renderer.state().controls.wizard->Start(3);
        for (int k = 0; k < 4; ++k) {
          ASSERT_EQ(session.Cycles()(1), 1u);
          in = session.Input(session.sink().Latest());
          in.interactive = true;
          renderer.Render(in, 2);
        }
      }
      const std::vector<CutText> cut = FindCutText(*ImGui::GetDrawData(), *ImGui::GetIO().Fonts);
      EXPECT_TRUE(cut.empty()) << cut.size() << " cut:\n" << Describe(cut);
      // Every plot in view: the panel has nothing to scroll to (a snapshot cannot scroll).
      const ImGuiWindow* plots = ImGui::FindWindowByName("###plots");
      ASSERT_NE(plots, nullptr);
      EXPECT_LE(plots->ScrollMax.y, 0.0f) << "the plots panel scrolls";
    }
  }
}

// The check itself: a label wider than its window, and a table header shortened to "...".
TEST(TextFitTest, ALabelWiderThanItsWindowAndAShortenedHeaderAreFound) {
  OffscreenDashboard context(cv::Size(400, 300), MonitorOptions());
  ImGui::GetIO().DisplaySize = ImVec2(400, 300);
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  ImGui::GetIO().Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // built, as a backend would
  ImGui::NewFrame();
  ImGui::SetNextWindowPos(ImVec2(10, 10));
  ImGui::SetNextWindowSize(ImVec2(120, 80));
  ImGui::Begin("narrow", nullptr, ImGuiWindowFlags_NoSavedSettings);
  ImGui::TextUnformatted("a label far wider than its window");
  ImGui::End();
  ImGui::Render();
  std::vector<CutText> cut = FindCutText(*ImGui::GetDrawData(), *ImGui::GetIO().Fonts);
  ASSERT_FALSE(cut.empty());
  EXPECT_EQ(cut[0].window, "narrow");
  EXPECT_FALSE(cut[0].ellipsis);

  ImGui::NewFrame();
  ImGui::SetNextWindowPos(ImVec2(10, 10));
  ImGui::SetNextWindowSize(ImVec2(200, 80));
  ImGui::Begin("table", nullptr, ImGuiWindowFlags_NoSavedSettings);
  if (ImGui::BeginTable("t", 2, ImGuiTableFlags_SizingStretchSame)) {
    ImGui::TableSetupColumn("a header much too long for its column");
    ImGui::TableSetupColumn("b");
    ImGui::TableHeadersRow();
    ImGui::EndTable();
  }
  ImGui::End();
  ImGui::Render();
  cut = FindCutText(*ImGui::GetDrawData(), *ImGui::GetIO().Fonts);
  ASSERT_FALSE(cut.empty());
  EXPECT_TRUE(cut.back().ellipsis) << Describe(cut);
}

TEST(TextFitTest, NothingIsCutWhileRunning) { ExpectNothingCut({}); }

TEST(TextFitTest, NothingIsCutWithBothCamerasRefused) {
  ExpectNothingCut({"trigger.mode=free_running"});
}

}  // namespace
}  // namespace tofguard::monitor
