// Files a user names (a robot config, a preset file, a floor model) read as bounded input: a
// FIFO, a directory or a device is refused at once naming the path, never waited on; a file
// larger, or with more values or deeper nesting, than such a file has is refused before its YAML
// tree is built (yaml-cpp's tree costs some 500 bytes a value).
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "engine/config.h"
#include "robot/config_file.h"
#include "robot/floor_model_file.h"
#include "robot/simulated_robot.h"
#include "tests/error_of.h"

namespace tofguard::robot {
using namespace tofguard::engine;
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A folder of its own, removed when the test ends.
struct Scratch {
  Scratch() {
    dir = fs::temp_directory_path() /
          ("tofguard_input_files_" + std::to_string(getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string Fifo(const std::string& name) const {
    const std::string path = (dir / name).string();
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0);
    return path;
  }
  std::string Folder(const std::string& name) const {
    const std::string path = (dir / name).string();
    fs::create_directory(path);
    return path;
  }
  std::string File(const std::string& name, const std::string& text) const {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  fs::path dir;
};

TEST(InputFilesTest, AFifoOrADirectoryAsTheRobotConfigIsRefusedNamingIt) {
  const Scratch s;
  const std::string fifo = s.Fifo("robot.yaml");
  EXPECT_EQ(ErrorOf([&] { LoadRobotConfig(fifo); }), fifo + ": not a regular file");
  const std::string dir = s.Folder("robot_dir.yaml");
  EXPECT_EQ(ErrorOf([&] { LoadRobotConfig(dir); }), dir + ": a directory, not a file");
}

TEST(InputFilesTest, AFifoAsAPresetFileIsRefusedNamingIt) {
  const Scratch s;
  const std::string fifo = s.Fifo("preset.yaml");
  EXPECT_EQ(ErrorOf([&] { LoadCommandConfig("", fifo, {}); }), fifo + ": not a regular file");
}

TEST(InputFilesTest, AFifoAsTheFloorCalibrationFileIsRefusedNamingIt) {
  const Scratch s;
  const std::string fifo = s.Fifo("floor_models.yaml");
  const RobotConfig config = LoadRobotConfig("", {"floor_calibration.file=" + fifo});
  EXPECT_EQ(ErrorOf([&] { LoadFloorModels(fifo, config); }), fifo + ": not a regular file");
}

TEST(InputFilesTest, AConfigFileLargerThanAnyConfigIsRefusedUnread) {
  const Scratch s;
  const std::string big = s.File("big.yaml", "rate_hz: 10\n# " + std::string(2 << 20, 'x') + "\n");
  EXPECT_EQ(ErrorOf([&] { LoadRobotConfig(big); }),
            big + ": " + std::to_string(fs::file_size(big)) +
                " bytes, more than the 1048576 this file may have");
}

// 600 kB of "0," is 300,000 values, which yaml-cpp would build into a tree of about 150 MB.
TEST(InputFilesTest, ADocumentOfMoreValuesThanAConfigHasIsRefusedBeforeItsTreeIsBuilt) {
  std::string list = "rate_hz: 10\nnoise: [";
  for (int i = 0; i < 300000; ++i) list += "0,";
  list += "0]\n";
  EXPECT_EQ(ErrorOf([&] { ParseRobotConfig(list, "many.yaml"); }),
            "many.yaml:2: more than 100000 YAML values, more than this file may have");
}

TEST(InputFilesTest, DeepNestingIsRefusedNamingTheLine) {
  const std::string deep =
      "rate_hz: 10\nx: " + std::string(100, '[') + std::string(100, ']') + "\n";
  EXPECT_EQ(ErrorOf([&] { ParseRobotConfig(deep, "deep.yaml"); }),
            "deep.yaml:2: nested deeper than 64 levels");
}

// A floor model file may hold what its cameras need (five images of their pixels), no more.
TEST(InputFilesTest, AFloorModelFileIsBoundedByItsCamerasSizes) {
  const Scratch s;
  const RobotConfig config = LoadRobotConfig("");
  std::string text = "format: tofguard-floor-model-2\ncameras:\n  - camera: left\n    range_m: [";
  for (int i = 0; i < 11 * 64 * 48 * 2; ++i) text += "1,";
  text += "1]\n";
  const std::string path = s.File("floor_models.yaml", text);
  EXPECT_THAT(ErrorOf([&] { LoadFloorModels(path, config); }), HasSubstr(path + ":4: more than "));
}

// Memory is bounded from the config before anything is allocated, naming the sizes and keys.
TEST(InputFilesTest, AConfigNeedingMoreMemoryThanItsLimitIsRefusedNamingTheKeys) {
  const std::vector<std::string> huge = {"cameras[0].width=4096", "cameras[0].height=4096",
                                         "cameras[1].width=4096", "cameras[1].height=4096",
                                         "engine.max_in_flight=64"};
  const std::string error = ErrorOf([&] { LoadRobotConfig("", huge); });
  EXPECT_THAT(error, HasSubstr("cameras 4096x4096 + 4096x4096 with 65 cycle slots"));
  EXPECT_THAT(error, HasSubstr("more than engine.memory_limit_mb 2048"));
  // The default robot, and two 640x480 cameras, fit the default limit; a recording's backlog
  // counts too.
  EXPECT_LT(EstimateMemory(LoadRobotConfig("")).bytes, size_t{16} << 20);
  const RobotConfig vga = LoadRobotConfig("", {"cameras[0].width=640", "cameras[0].height=480",
                                               "cameras[1].width=640", "cameras[1].height=480"});
  EXPECT_NO_THROW(CheckMemoryLimit(vga, 16));
  EXPECT_THAT(ErrorOf([&] { CheckMemoryLimit(vga, 4096); }),
              HasSubstr("and a recording backlog of 4096"));
}

}  // namespace
}  // namespace tofguard::robot
