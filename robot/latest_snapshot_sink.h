// The newest finished cycle, handed to a viewer on another thread (the monitor). A triple
// buffer: the engine's delivery node copies the cycle into a buffer no one reads, then swaps it
// with the "ready" buffer under a mutex held for two pointer moves; the viewer swaps "ready" with
// the buffer it reads under the same mutex and then reads at leisure. The engine never waits for
// the viewer, older cycles are simply overwritten, and once the buffers have their sizes (after
// the first three copies) nothing is allocated.
//
// A viewer draws at most some 60 frames a second, so the deep copy (~125 KB at 64x48) is made
// only for a cycle that can be seen: the first, one at least min_copy_interval (steady clock,
// the slot's out_wall_ns) after the last copy, and the last of every Engine::Run() call
// (CycleSlot::last_of_run), so that a paused engine shows the last cycle it delivered. In
// real-time runs (10 Hz, cycles 100 ms apart) every cycle is copied; in fast mode (thousands a
// second) about one per interval. The health counters, rates and latency histogram are updated
// on every cycle all the same. Edge: a Run() ended by Engine::RequestStop() may mark no cycle as
// its last, so after a stop the snapshot can be up to min_copy_interval older than the last
// cycle delivered. (Cycles dropped for overload, real-time only, never reach a sink, and the
// last of a run is never one of them.)
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "core/stats.h"
#include "engine/engine.h"

namespace tofguard::robot {

// How one sensor has been delivering, as seen by the sink.
struct SourceHealth {
  uint64_t delivered = 0;       // cycles in which it delivered usable data
  uint64_t failed = 0;          // cycles in which it delivered nothing usable
  int64_t last_ok_wall_ns = 0;  // steady clock (SteadyNowNs) of the last usable delivery, 0 = never
  // Sensor clock: the sensor's own stamp of its last usable delivery (a camera's exposure start,
  // the laser's scan stamp; meaningful when delivered > 0) and the stamp this cycle's input was
  // expected with (the trigger chain's timing), so that expected - last_ok is the data's age.
  int64_t last_ok_stamp_ns = 0;
  int64_t expected_stamp_ns = 0;
  // Usable deliveries per second over the last few, from the sensor's own stamps.
  double rate_hz = 0.0;
  bool used = false;  // this cycle's input was used
  // Why not: the boundary checks' reason, or kOk when the input passed but a step failed.
  nodes::InputFault fault = nodes::InputFault::kOk;
};

// Index of the laser in CycleSnapshot::sources; cameras come first, by sensor id (entries
// between the last camera and the laser are unused).
inline constexpr int kLaserSource = kMaxCameras;

// A deep copy of one finished cycle: what the monitor draws.
struct CycleSnapshot {
  bool valid = false;  // false until the first cycle arrived
  // The sink's delivery counter at this cycle, 1 for the first cycle delivered: grows with every
  // copy, with gaps for the cycles delivered but not copied (so never assume seq + 1 is next).
  uint64_t seq = 0;
  uint64_t cycle = 0;
  hw::CycleTiming timing;
  engine::ProcessingOptions options;  // in force for this cycle
  // Per camera, as the slot's (sized as CycleSlot's until the first copy).
  std::vector<TofFrame> frames = std::vector<TofFrame>(engine::kDefaultCameraCount);
  std::array<bool, kMaxCameras> frame_ok{};
  std::vector<CameraResult> results = std::vector<CameraResult>(engine::kDefaultCameraCount);
  LaserScan laser;
  bool laser_ok = false;
  GroundTruth truth;
  VirtualScan scan;         // with its degraded flags and sources_out
  int64_t out_wall_ns = 0;  // steady clock when the scan left the graph
  double latency_s = 0.0;   // end-to-end, first exposure start to scan out
  // Per step (Engine::StepNames()), wall time.
  std::vector<int64_t> step_ns =
      std::vector<int64_t>(engine::StepTimeCount(engine::kDefaultCameraCount), 0);
  std::array<SourceHealth, kMaxCameras + 1> sources;  // cameras by sensor id; kLaserSource
  double cycle_rate_hz = 0.0;                         // over the last few cycles, wall clock
  // Per camera: the images hold every image_step-th pixel of each row and column (ImageStep), 1
  // = all of them. The remote monitor's stream sends large images so.
  std::array<int, kMaxCameras> image_step = [] {
    std::array<int, kMaxCameras> a;
    a.fill(1);
    return a;
  }();

  int camera_count() const { return static_cast<int>(frames.size()); }
};

// The smallest step s >= 1 for which every s-th pixel of a cols x rows image, ceil(cols / s) x
// ceil(rows / s) of them, is at most max_pixels; 1 for max_pixels <= 0 (every pixel).
int ImageStep(int cols, int rows, int max_pixels);
// Pixel (step v, step u) of `in` as pixel (v, u) of *out (ceil(rows / step) x ceil(cols / step),
// created only when that size or the type differ); 1, 4 or 12 bytes a pixel (mono8, 32FC1,
// 32FC3), step >= 1.
void DecimateImage(const cv::Mat& in, int step, cv::Mat* out);
// The inverse for display: pixel (v, u) of *out (`size`) is pixel (v / step, u / step) of `in`,
// which must be DecimateImage's size for `size`.
void ExpandImage(const cv::Mat& in, int step, cv::Size size, cv::Mat* out);

// Copies the slot's data into *out (seq, health and rates are the sink's and left alone),
// reusing out's buffers; each camera's images decimated to at most max_image_pixels
// (ImageStep; <= 0: all of them).
void CopyCycle(const engine::CycleSlot& slot, CycleSnapshot* out, int max_image_pixels = 0);

inline constexpr std::chrono::nanoseconds kDefaultMinCopyInterval = std::chrono::milliseconds(5);

class LatestSnapshotSink : public engine::ScanSink {
 public:
  // seq of the first cycle delivered is first_seq + 1. A cycle is copied for the viewer at most
  // once per min_copy_interval, besides the first and the last of every Run() (see above), its
  // images decimated to at most max_image_pixels each (CopyCycle).
  explicit LatestSnapshotSink(uint64_t first_seq = 0,
                              std::chrono::nanoseconds min_copy_interval = kDefaultMinCopyInterval,
                              int max_image_pixels = 0);
  LatestSnapshotSink(const LatestSnapshotSink&) = delete;
  LatestSnapshotSink& operator=(const LatestSnapshotSink&) = delete;

  // Engine side, from its serial delivery node.
  void Consume(const engine::CycleSlot& slot) override;

  // Viewer side, from one thread: the newest cycle delivered so far (valid = false before the
  // first). The reference stays valid and unchanged until the next call.
  const CycleSnapshot& Latest();
  // End-to-end latency of every cycle seen; thread-safe.
  TimingSummary latency() const { return latency_.Summary(); }
  // Cycles copied for the viewer so far (at most the cycles delivered), and the time those
  // copies took the engine's delivery node (steady clock); thread-safe.
  uint64_t copies() const { return copies_.load(std::memory_order_relaxed); }
  int64_t copy_ns() const { return copy_ns_.load(std::memory_order_relaxed); }

 private:
  // Wall stamps of the last kWindow events, for a rate.
  struct RateWindow {
    static constexpr int kWindow = 16;
    std::array<int64_t, kWindow> stamps_ns{};
    uint64_t count = 0;
    void Add(int64_t ns);
    double RateHz() const;
  };

  std::array<CycleSnapshot, 3> buffers_;
  CycleSnapshot* writing_;  // engine side only
  CycleSnapshot* reading_;  // viewer side only
  std::mutex mutex_;        // guards ready_ and fresh_
  CycleSnapshot* ready_;
  bool fresh_ = false;

  const int64_t min_copy_interval_ns_;
  const int max_image_pixels_;
  std::atomic<uint64_t> copies_{0};  // written on the engine side only
  std::atomic<int64_t> copy_ns_{0};  // likewise

  // Engine side only.
  uint64_t delivered_ = 0;
  int64_t last_copy_wall_ns_ = 0;  // out_wall_ns of the last cycle copied (when copies_ > 0)
  std::array<SourceHealth, kMaxCameras + 1> health_;
  std::array<RateWindow, kMaxCameras + 1> source_rates_;
  RateWindow cycle_rate_;
  DurationHistogram latency_;
};

// What a viewer does with each new snapshot it takes: the monitor's per-frame work, for the
// monitor-attached bench. Called from the viewer's thread only.
class SnapshotViewer {
 public:
  virtual ~SnapshotViewer() = default;
  virtual void View(const CycleSnapshot& snapshot) = 0;
};
using SnapshotViewerFactory =
    std::function<std::unique_ptr<SnapshotViewer>(const engine::RobotConfig&)>;

// A viewer's thread, as the monitor's GUI loop: every 1/hz s it takes the sink's newest snapshot
// and, when it is new, hands it to `viewer` (may be null: the take alone). Runs from
// construction to destruction; sink and viewer must outlive it.
class SnapshotViewerThread {
 public:
  SnapshotViewerThread(LatestSnapshotSink* sink, SnapshotViewer* viewer, double hz);
  ~SnapshotViewerThread();
  SnapshotViewerThread(const SnapshotViewerThread&) = delete;
  SnapshotViewerThread& operator=(const SnapshotViewerThread&) = delete;
  // New snapshots handed on so far, and the CPU time the thread has used (its own clock).
  uint64_t frames() const { return frames_.load(); }
  int64_t cpu_ns() const { return cpu_ns_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> frames_{0};
  std::atomic<int64_t> cpu_ns_{0};
  std::thread thread_;  // last: starts when the rest is ready
};

}  // namespace tofguard::robot
