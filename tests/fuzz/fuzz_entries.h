// The fuzz targets' bodies, shared by the libFuzzer binaries (tests/fuzz/*_fuzz.cpp, built by
// tests/fuzz/run.sh) and by the corpus replay test of the normal build
// (tests/engine/fuzz_corpus_test.cpp), so every committed seed and finding stays a regression
// test. Each one feeds untrusted bytes to a reader of recordings the way a replay does; a
// ConfigError is the expected answer to bad input, anything else escaping is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/recording_reader.h"
#include "engine/yaml_reader.h"
#include "hw/recording_format.h"

namespace tofguard::fuzz {

// CSV files of a recording: the first byte picks the file (frames, laser, truth), the second the
// scan length (1..16 beams), the rest is the file.
inline int FuzzCsv(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const int kind = data[0] % 3;
  const int beams = 1 + data[1] % 16;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 2, size - 2));
  bool cut = false;
  try {
    if (kind == 0) {
      hw::recording::ReadFrameCsv(in, "frames.csv", &cut);
    } else if (kind == 1) {
      for (const hw::recording::RangesRow& row :
           hw::recording::ReadLaserCsv(in, "laser.csv", beams, &cut)) {
        if (!row.ranges_m.empty() && row.ranges_m.size() != static_cast<size_t>(beams)) {
          __builtin_trap();  // a row of the wrong length got through
        }
      }
    } else {
      hw::recording::ReadTruthCsv(in, "truth.csv", beams, &cut);
    }
  } catch (const ConfigError&) {
  }
  return 0;
}

// recording.yaml and the robot.yaml it names, as the reader parses them.
inline int FuzzRecordingYaml(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    engine::ParseRecordingManifest(text, "recording.yaml");
  } catch (const ConfigError&) {
  }
  try {
    engine::ParseRecordedRobot(text, "robot.yaml");
  } catch (const ConfigError&) {
  }
  return 0;
}

// A frame PNG of the default 64 x 48 camera, as each of the three streams. The decode buffer
// lives across inputs as the replay's does, and every result must equal a decode into a fresh
// buffer: an input that leaves the previous image in the buffer is a finding.
inline int FuzzPngFrame(const uint8_t* data, size_t size) {
  if (size > hw::recording::MaxPngBytes(64, 48)) return 0;  // the reader refuses these unread
  static cv::Mat kept_scratch;
  for (const auto& [scale, zero_is_nan] : {std::pair{1000.0, true}, std::pair{4.0, false}}) {
    cv::Mat_<float> kept;
    const std::string kept_problem =
        hw::recording::DecodePng16(data, size, 64, 48, scale, zero_is_nan, &kept_scratch, &kept);
    cv::Mat fresh_scratch;
    cv::Mat_<float> fresh;
    const std::string fresh_problem =
        hw::recording::DecodePng16(data, size, 64, 48, scale, zero_is_nan, &fresh_scratch, &fresh);
    if (kept_problem != fresh_problem) __builtin_trap();
    if (!kept_problem.empty()) continue;
    if (kept.rows != 48 || kept.cols != 64) __builtin_trap();
    if (std::memcmp(kept.data, fresh.data, kept.total() * sizeof(float)) != 0) __builtin_trap();
  }
  return 0;
}

}  // namespace tofguard::fuzz
