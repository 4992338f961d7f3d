#include "app/drive.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "robot/drive_config.h"
#include "tests/low_box_course.h"

namespace tofguard::app {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string WriteLowBoxCourse() { return test::WriteLowBoxCourse("low_box_course.yaml"); }

// The baseline the thesis started from: the laser alone drives into what lies below its plane.
TEST(DriveTest, TheLaserAloneDrivesIntoALowBox) {
  DriveOptions o;
  o.course_path = WriteLowBoxCourse();
  o.laser_only = true;
  const DriveResult r = RunDrive(o);
  ASSERT_FALSE(r.contacts.empty());
  EXPECT_EQ(r.contacts[0].object, "box");
  EXPECT_EQ(r.contacts[0].where, "front");
  EXPECT_GT(r.contacts[0].speed_mps, 0.3);
  EXPECT_FALSE(r.passed);
  EXPECT_THAT(r.verdict, HasSubstr("box hit"));
}

// The same course through the cameras: the box is seen and swerved round, but once beside the
// robot it is out of the cameras' view, and the turn back toward the goal sweeps the robot's
// side into it (the thesis's side collisions, 5.4). With the obstacle memory it is not.
TEST(DriveTest, ABoxPassedIsHitFromTheSideWithoutMemoryAndNotWithIt) {
  DriveOptions o;
  o.course_path = WriteLowBoxCourse();
  o.memory = false;
  const DriveResult without = RunDrive(o);
  ASSERT_FALSE(without.contacts.empty()) << without.verdict;
  EXPECT_EQ(without.contacts[0].where, "side");
  EXPECT_EQ(without.contacts[0].object, "box");

  o.memory = true;
  const DriveResult with = RunDrive(o);
  EXPECT_TRUE(with.contacts.empty()) << with.verdict;
  EXPECT_TRUE(with.passed);
  ASSERT_EQ(with.hazards.size(), 1u);
  EXPECT_GT(with.hazards[0].min_clearance_m, 0.02);
  EXPECT_GT(with.path_m, 1.0) << "it drove past the box";
  int remembered = 0;
  for (const DriveSample& s : with.samples) remembered = std::max(remembered, s.remembered_beams);
  EXPECT_GT(remembered, 0);
  // The wheel odometry drifted, within what the drift allows over ~1.3 m.
  EXPECT_GT(with.odometry_error_m, 0.0);
  EXPECT_LT(with.odometry_error_m, 0.03);
}

TEST(DriveTest, BadOptionsAndDriveConfigsAreRefusedByName) {
  DriveOptions o;
  o.course_path = WriteLowBoxCourse();
  o.laser_only = true;
  o.record_dir = ::testing::TempDir() + "never";
  EXPECT_THROW(RunDrive(o), ConfigError);
  // A base that brakes less hard than the speed governor assumes is refused.
  o.record_dir.clear();
  o.drive_config_path = ::testing::TempDir() + "weak_brakes.yaml";
  std::ofstream(o.drive_config_path) << "motion: {deceleration_mps2: 0.3}\n";
  try {
    RunDrive(o);
    ADD_FAILURE() << "weak brakes accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("weak_brakes.yaml"), HasSubstr("deceleration_mps2")));
  }
  auto error_of = [](const std::string& text) {
    try {
      robot::ParseDriveConfig(text, "d.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of("planner:\n  lookahed_m: 2\n"),
              AllOf(HasSubstr("d.yaml:2"), HasSubstr("lookahed_m")));
  EXPECT_THAT(error_of("motion:\n  deceleration_mps2: -1\n"),
              AllOf(HasSubstr("d.yaml:2"), HasSubstr("deceleration_mps2")));
  EXPECT_THAT(error_of("planner:\n  deceleration_mps2: 2\n"),
              HasSubstr("motion.deceleration_mps2"));
  EXPECT_EQ(error_of("processing_s: 0.02\n"), "");
}

}  // namespace
}  // namespace tofguard::app
