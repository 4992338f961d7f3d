// Replay of a recording directory (docs/recording-format.md): its data files checked and indexed
// by cycle, and TofCamera / LaserScanner / TruthSource twins that serve them, so the engine runs
// on a recording as it runs on the simulator. The engine's cycle k is the recording's k-th whole
// cycle (its seq differs where the recorded run dropped cycles). recording.yaml and the robot
// config are read by robot/recording_reader.h, which hands this layer the sensor configs.
//
// Errors at the edge: a malformed CSV row is a ConfigError naming the file and line when the
// recording is opened; a frame that cannot be served later (PNG missing, truncated, of another
// size) makes that camera's Acquire return false, which the engine reports as a blocked sector,
// and is counted here and logged once per kind.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hw/recording_format.h"
#include "hw/sensors.h"

namespace tofguard::hw {

struct RecordingLayout {
  std::string dir;
  std::vector<CameraConfig> cameras;  // camera order; each name is its folder under cameras/
  LaserConfig laser;
  int format_version = recording::kFormatVersion;  // 1: 16-bit PNG frames, 2: float TIFF
  recording::Scales scales;                        // version 1's
};

// The CSV files of a recording, read once by Open() and read-only afterwards, plus thread-safe
// counters of the frames that could not be served (the cameras are acquired concurrently).
class RecordingIndex final : public CycleMap {
 public:
  // Reads laser.csv, every camera's frames.csv and, if present, truth.csv. The cycles are
  // laser.csv's rows (the writer ends every cycle with its laser row); trailing cycles that are
  // not whole (a camera's row or PNG missing: the recording was cut off there) are left out and
  // counted in cut_cycles(). Throws ConfigError naming the file and line.
  static std::shared_ptr<RecordingIndex> Open(const RecordingLayout& layout);

  const RecordingLayout& layout() const { return layout_; }
  size_t cycles() const { return scans_.size(); }
  uint64_t seq(size_t cycle) const { return scans_[cycle].seq; }
  // The recorded seq of `cycle`; past the end, the last seq plus the cycles beyond it.
  uint64_t SensorCycle(uint64_t cycle) const override;
  // Camera `camera`'s row for `cycle`, or null when its frames.csv has none.
  const recording::FrameRow* frame(int camera, size_t cycle) const;
  const recording::RangesRow& scan(size_t cycle) const { return scans_[cycle]; }
  // Null when the cycle has no ground truth (no truth.csv, or no row).
  const recording::RangesRow* truth(size_t cycle) const;
  bool has_truth() const { return has_truth_; }
  std::string FramePath(int camera, uint64_t seq, recording::Stream stream) const;
  size_t cut_cycles() const { return cut_cycles_; }
  // What Open() left out and why, one line each, for the run summary.
  const std::vector<std::string>& notes() const { return notes_; }

  enum class Skip { kBeyondEnd, kNoRow, kBadFile };
  // A frame that could not be served: counted, and the first of each kind logged to stderr.
  void CountSkip(Skip kind, const std::string& problem);
  uint64_t skipped_frames() const { return skipped_.load(); }
  std::string first_skip() const;

 private:
  explicit RecordingIndex(const RecordingLayout& layout) : layout_(layout) {}
  bool CycleIsWhole(size_t cycle) const;

  RecordingLayout layout_;
  std::vector<recording::RangesRow> scans_;
  std::vector<std::vector<recording::FrameRow>> frames_;  // per camera, in seq order
  std::vector<std::vector<int>> frame_of_cycle_;          // per camera and cycle, -1 = no row
  std::vector<recording::RangesRow> truths_;
  std::vector<int> truth_of_cycle_;
  bool has_truth_ = false;
  size_t cut_cycles_ = 0;
  std::vector<std::string> notes_;

  std::atomic<uint64_t> skipped_{0};
  std::atomic<bool> logged_[3] = {false, false, false};
  mutable std::mutex first_mutex_;
  std::string first_skip_;
};

// Serves one camera's recorded frames. Not thread-safe (one Acquire at a time, as TofCamera
// says); several cameras may share the index.
class ReplayTofCamera : public TofCamera {
 public:
  ReplayTofCamera(std::shared_ptr<RecordingIndex> index, int camera);

  const CameraConfig& config() const override { return config_; }
  // Stored only: a recording cannot be re-exposed.
  void SetIntegrationTime(double seconds) override { integration_s_ = seconds; }
  void SetFrameRate(double hz) override { frame_rate_hz_ = hz; }
  void SetTriggerMode(TriggerMode mode) override { trigger_mode_ = mode; }
  // Decodes the recording's frame of cycle `cycle` into *frame: images from the PNGs, stamps
  // and flags from frames.csv (the trigger edge, not recorded, from `timing`). Returns false
  // when the recorded camera delivered nothing that cycle, and, counted as a skip, when the
  // frame is missing or unreadable or the cycle is past the end. Never throws.
  bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) override;

  double integration_s() const { return integration_s_; }

 private:
  bool Load(uint64_t seq, recording::Stream stream, cv::Mat_<float>* image);

  std::shared_ptr<RecordingIndex> index_;
  int camera_;
  CameraConfig config_;
  double integration_s_;
  double frame_rate_hz_ = 10.0;
  TriggerMode trigger_mode_ = TriggerMode::kChained;
  std::vector<uint8_t> bytes_;  // file buffer, reused
  cv::Mat scratch_;             // decoded 16-bit image, reused
};

class ReplayLaser : public LaserScanner {
 public:
  explicit ReplayLaser(std::shared_ptr<RecordingIndex> index);
  const LaserConfig& config() const override { return index_->layout().laser; }
  // Copies the recorded scan of `cycle` with its recorded stamp; false when the recorded laser
  // delivered nothing or the cycle is past the end. Never throws.
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override;

 private:
  std::shared_ptr<RecordingIndex> index_;
};

class ReplayTruth : public TruthSource {
 public:
  explicit ReplayTruth(std::shared_ptr<RecordingIndex> index);
  // The recorded truth of `cycle`, or valid = false where there is none.
  void Fill(uint64_t cycle, GroundTruth* truth) override;

 private:
  std::shared_ptr<RecordingIndex> index_;
};

}  // namespace tofguard::hw
