// The fuzz targets' bodies, shared by the libFuzzer binaries (tests/fuzz/*_fuzz.cpp, built by
// tests/fuzz/run.sh) and by the corpus replay test of the normal build
// (tests/robot/fuzz_corpus_test.cpp), so every committed seed and finding stays a regression
// test. Each one feeds untrusted bytes to a reader of recordings the way a replay does; a
// ConfigError is the expected answer to bad input, anything else escaping is a finding.
#pragma once

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "core/yaml_reader.h"
#include "engine/config.h"
#include "engine/engine.h"
#include "hw/recording_format.h"
#include "hw/trigger_chain.h"
#include "robot/config_file.h"
#include "robot/recording_reader.h"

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
    robot::ParseRecordingManifest(text, "recording.yaml");
  } catch (const ConfigError&) {
  }
  try {
    robot::ParseRecordedRobot(text, "robot.yaml");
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

// A whole recording, built from the input's bytes and replayed through the engine as `run
// --replay` does: a few cycles of two 8x6 cameras and a 361-beam laser, each cycle's seq step,
// stamps, flags and laser ranges drawn from the bytes, each frame PNG valid, bit-flipped,
// truncated or missing, and the rest of the input appended to one of the CSV files. The
// recording must be refused with a ConfigError or replay every whole cycle with no NaN range.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t Next() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::string Rest() {
    const std::string rest(reinterpret_cast<const char*>(data_) + pos_, size_ - pos_);
    pos_ = size_;
    return rest;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

inline void WriteBytes(const std::string& path, const void* bytes, size_t size) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(static_cast<const char*>(bytes), static_cast<std::streamsize>(size));
}

inline int FuzzRecording(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  namespace rec = hw::recording;
  static const engine::RobotConfig robot =
      robot::LoadRobotConfig("", {"cameras[0].width=8", "cameras[0].height=6", "cameras[1].width=8",
                                  "cameras[1].height=6", "floor.method=simple"});
  const fs::path dir =
      fs::temp_directory_path() / ("tofguard_fuzz_recording_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (const CameraConfig& cam : robot.cameras) fs::create_directories(dir / "cameras" / cam.name);
  const std::string manifest =
      "format_version: 1\nrobot: robot.yaml\n"
      "scales: {distance_per_m: 1000, amplitude: 4, intensity: 4}\n";
  WriteBytes((dir / "recording.yaml").string(), manifest.data(), manifest.size());
  engine::RobotConfig plain = robot;
  plain.preset.clear();
  const std::string robot_yaml = robot::RobotConfigYaml(plain);
  WriteBytes((dir / "robot.yaml").string(), robot_yaml.data(), robot_yaml.size());

  static const hw::TriggerChain chain(
      robot.trigger, robot.rate_hz,
      {robot.cameras[0].integration_s, robot.cameras[1].integration_s});
  ByteReader in(data, size);
  const int cycles = 1 + in.Next() % 4;
  std::string laser = std::string(rec::kLaserCsvHeader) + "\n";
  std::array<std::string, engine::kDefaultCameraCount> frames;
  for (std::string& f : frames) f = std::string(rec::kFrameCsvHeader) + "\n";
  uint64_t seq = 0;
  for (int c = 0; c < cycles; ++c) {
    seq += in.Next() % 3;  // 0: a repeated seq, refused; 2: a gap
    // The trigger chain's own stamps for the seq, or shifted by 30-90 ms.
    const hw::CycleTiming timing = chain.Timing(seq);
    const int64_t shift = (in.Next() % 4) * 30'000'000;
    for (int k = 0; k < engine::kDefaultCameraCount; ++k) {
      const uint8_t choice = in.Next();
      const hw::ExposureTiming& t = timing.camera[k];
      rec::FrameRow row{seq,
                        t.ready_ns + shift,
                        t.exposure_start_ns + shift,
                        t.exposure_end_ns + shift,
                        robot.cameras[k].integration_s * 1e6,
                        (choice & 0x80) ? rec::kFlagNoFrame : (choice & 0x3u)};
      rec::AppendFrameRow(row, &frames[k]);
      if (row.flags & rec::kFlagNoFrame) continue;
      for (rec::Stream stream : rec::kStreams) {
        const uint8_t how = in.Next();
        cv::Mat_<float> image(6, 8, 0.3f + 0.01f * (how % 64) + 0.002f * c);
        std::vector<uint8_t> png;
        uint64_t clipped = 0;
        rec::EncodePng16(image, stream == rec::Stream::kDistance ? 1000.0 : 4.0,
                         stream == rec::Stream::kDistance, &png, &clipped);
        const size_t at = in.Next() % png.size();
        if (how % 4 == 1) png[at] ^= static_cast<uint8_t>(1u << (in.Next() % 8));  // bit flip
        if (how % 4 == 2) png.resize(at);                                          // truncated
        if (how % 4 == 3) continue;                                                // missing
        WriteBytes(
            (dir / "cameras" / robot.cameras[k].name / rec::FramePngName(seq, stream)).string(),
            png.data(), png.size());
      }
    }
    std::vector<float> ranges(static_cast<size_t>(robot.laser.beams));
    for (float& r : ranges) {
      const uint8_t b = in.Next();
      r = b == 255   ? std::numeric_limits<float>::quiet_NaN()
          : b == 254 ? std::numeric_limits<float>::infinity()
                     : 0.05f * b;
    }
    rec::AppendLaserRow(seq, timing.laser_stamp_ns + shift, (in.Next() & 0x10) ? nullptr : &ranges,
                        &laser);
  }
  // The rest of the input lands in one of the files, as damage or as extra rows.
  const uint8_t where = in.Next() % 3;
  const std::string rest = in.Rest();
  (where == 0 ? laser : frames[where - 1]) += rest;
  WriteBytes((dir / "laser.csv").string(), laser.data(), laser.size());
  for (int k = 0; k < engine::kDefaultCameraCount; ++k) {
    WriteBytes((dir / "cameras" / robot.cameras[k].name / "frames.csv").string(), frames[k].data(),
               frames[k].size());
  }

  try {
    const std::unique_ptr<robot::Replay> replay = robot::OpenReplay(dir.string());
    struct NoNaN : engine::ScanSink {
      void Consume(const engine::CycleSlot& slot) override {
        ++scans;
        for (float r : slot.scan.range_m) {
          if (std::isnan(r)) __builtin_trap();  // NaN reads as free space
        }
      }
      uint64_t scans = 0;
    } sink;
    engine::Engine engine(replay->config, replay->sensors(), engine::RunSettings{1, false});
    engine.AddSink(&sink);
    engine.Run(replay->cycles());
    if (sink.scans != replay->cycles()) __builtin_trap();  // a cycle lost
  } catch (const ConfigError&) {
  }
  fs::remove_all(dir);
  return 0;
}

}  // namespace tofguard::fuzz
