#include "robot/drive_session.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/low_box_course.h"

namespace tofguard::robot {
namespace {

std::string WriteLowBoxCourse() { return test::WriteLowBoxCourse("session_low_box_course.yaml"); }

// What the monitor steps is the drive `tofguard drive` runs: the same contacts, path and end.
TEST(DriveSessionTest, StepwiseItIsTheDriveRunDriveRuns) {
  DriveOptions o;
  o.course_path = WriteLowBoxCourse();
  o.laser_only = true;  // cheap: no cameras to render
  DriveSession session(o);
  EXPECT_EQ(session.engine(), nullptr);
  int steps = 0;  // those that did not end the drive
  while (session.Step()) ++steps;
  EXPECT_FALSE(session.Step());  // ended: stays ended
  const DriveResult& stepped = session.result();
  const DriveResult whole = RunDrive(o);
  ASSERT_TRUE(stepped.finished);
  EXPECT_EQ(stepped.cycles, whole.cycles);
  EXPECT_GE(steps, stepped.cycles - 1);
  EXPECT_DOUBLE_EQ(stepped.path_m, whole.path_m);
  ASSERT_EQ(stepped.contacts.size(), whole.contacts.size());
  ASSERT_FALSE(stepped.contacts.empty());
  EXPECT_EQ(stepped.contacts[0].object, "box");
  EXPECT_DOUBLE_EQ(stepped.contacts[0].t_s, whole.contacts[0].t_s);
  EXPECT_EQ(stepped.verdict, whole.verdict);
}

TEST(DriveSessionTest, TheCourseMapMarksTheBoxAsAHazard) {
  DriveOptions o;
  o.course_path = WriteLowBoxCourse();
  o.laser_only = true;
  DriveSession session(o);
  const CourseArea area = CourseAreaOf(session.course(), {}, 0.5, 400.0);
  const cv::Mat map = DrawCourse(*session.course().scene, session.drive_config().contact, area);
  ASSERT_EQ(map.cols, area.width());
  const cv::Point2d box = area.At(1.03, 0.07), floor = area.At(0.4, 0.3);
  EXPECT_EQ(map.at<cv::Vec3b>(cv::Point(box)), cv::Vec3b(90, 90, 90));
  EXPECT_EQ(map.at<cv::Vec3b>(cv::Point(floor)), cv::Vec3b(255, 255, 255));
}

}  // namespace
}  // namespace tofguard::robot
