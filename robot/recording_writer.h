// Records a run into a directory (docs/recording-format.md), as a ScanSink.
//
// Consume(), on the engine's delivery thread, only copies the cycle's frames, laser scan and
// ground truth into a ring of `backlog` entries preallocated at construction (no allocation per
// cycle once the images are sized); a writer thread of its own encodes and writes them. When the
// ring is full the options choose: block (Consume waits for the writer: the graph slows, nothing
// is lost) or drop (the cycle is not recorded, and counted). Every frame file is written under a
// temporary name and renamed, every CSV row is flushed with its cycle, and a cycle ends with its
// laser.csv row, so a recording cut off by a crash reads up to its last whole cycle. A write
// error (disk full, ...) stops the recording with one message on stderr and in stats().error;
// the run and its other sinks go on unaffected.
#pragma once

#include <array>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/config.h"
#include "engine/engine.h"
#include "hw/recording_format.h"

namespace tofguard::robot {

enum class WhenBacklogFull { kBlock, kDrop };

struct RecordingOptions {
  int backlog = 16;  // cycles queued between the delivery thread and the writer, 1..4096
  WhenBacklogFull when_full = WhenBacklogFull::kBlock;
  bool truth = false;  // write truth.csv: each cycle's ground truth, where it is valid

  // The first problem, or "".
  std::string Validate() const;
};

// One cycle as it goes to disk: per camera its frame, when frame_ok; the laser scan, when
// laser_ok; the ground truth, when valid (and truth.csv is written).
struct RecordedCycle {
  uint64_t seq = 0;
  std::vector<TofFrame> frames;  // per camera, in config order
  std::array<bool, kMaxCameras> frame_ok{};
  LaserScan laser;
  bool laser_ok = false;
  GroundTruth truth;
};

// The files of one recording, written synchronously: what RecordingWriter's thread and
// `tofguard import` (robot/recording_import.h) share, so that both write the same format. Not
// thread-safe.
class RecordingFiles {
 public:
  // Creates `dir` (and its parents; one that already holds a recording is refused), writes
  // robot.yaml (`config` in the robot file format), floor_models.yaml when `floor_models` is
  // given, the CSV headers (truth.csv with `truth`) and recording.yaml. Throws ConfigError naming
  // the path.
  RecordingFiles(const std::string& dir, const engine::RobotConfig& config,
                 const engine::FloorModels* floor_models, bool truth);
  RecordingFiles(const RecordingFiles&) = delete;
  RecordingFiles& operator=(const RecordingFiles&) = delete;

  // Writes one cycle in the documented order (frame files, frames.csv rows, truth.csv row, and
  // last the laser.csv row that makes the cycle part of the recording). Returns "" or the
  // problem, naming the file.
  std::string Write(const RecordedCycle& cycle);
  // Closes the CSV files; "" or the problem. Later calls return "".
  std::string Close();

  struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  using CsvFile = std::unique_ptr<std::FILE, FileCloser>;

 private:
  std::string WriteRow(std::FILE* file, const std::string& path);

  std::string dir_;
  engine::RobotConfig config_;
  std::vector<std::string> frames_csv_path_;  // per camera
  std::vector<CsvFile> frames_csv_;
  std::string laser_csv_path_;
  CsvFile laser_csv_;
  std::string truth_csv_path_;
  CsvFile truth_csv_;
  std::string line_;
  std::vector<uint8_t> tiff_;
};

struct RecordingStats {
  uint64_t cycles_written = 0;    // whole cycles on disk
  uint64_t dropped = 0;           // not recorded: the backlog was full (when_full = drop)
  uint64_t lost_after_error = 0;  // not recorded: the recording had stopped on a write error
  int max_backlog_seen = 0;
  std::string error;  // the write error that stopped the recording, "" if none
};

class RecordingWriter : public engine::ScanSink {
 public:
  // Creates `dir` (and its parents; one that already holds a recording is refused), writes
  // recording.yaml, robot.yaml (`config` in the robot file format), floor_models.yaml when
  // `floor_models` is given and the CSV headers, and starts the writer thread. Throws
  // ConfigError naming the path.
  RecordingWriter(const std::string& dir, const engine::RobotConfig& config,
                  const engine::FloorModels* floor_models, const RecordingOptions& options);
  ~RecordingWriter() override;
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  void Consume(const engine::CycleSlot& slot) override;
  // Writes what is queued, stops the writer thread and closes the files. Call after the last
  // Consume; later calls return the same statistics.
  RecordingStats Close();
  // The statistics so far; any thread.
  RecordingStats stats() const;
  const std::string& dir() const { return dir_; }

 private:
  void WriterLoop();

  std::string dir_;
  engine::RobotConfig config_;
  RecordingOptions options_;
  RecordingFiles files_;  // the writer thread's, once started

  std::vector<RecordedCycle> ring_;  // sized once
  mutable std::mutex mutex_;         // guards head_, size_, closing_, failed_, stats_
  std::condition_variable not_empty_;
  std::condition_variable not_full_;
  size_t head_ = 0;
  size_t size_ = 0;
  bool closing_ = false;
  bool closed_ = false;
  bool failed_ = false;
  RecordingStats stats_;
  std::thread writer_;
};

}  // namespace tofguard::robot
