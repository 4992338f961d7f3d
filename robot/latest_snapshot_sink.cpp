#include "robot/latest_snapshot_sink.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <string>
#include <utility>

namespace tofguard::robot {

int ImageStep(int cols, int rows, int max_pixels) {
  if (max_pixels <= 0) return 1;
  int step = 1;
  const auto kept = [&](int s) {
    return static_cast<int64_t>((cols + s - 1) / s) * ((rows + s - 1) / s);
  };
  while (kept(step) > max_pixels && step < std::max(cols, rows)) ++step;
  return step;
}

namespace {

// f.template operator()<T>() for T the pixel type of `image`: mono8, 32FC1, or the 32FC3 rays
// of a PixelGeometry (one type per element size; the copies below only move bytes).
template <typename F>
void ForPixelType(const cv::Mat& image, const char* what, F&& f) {
  switch (image.elemSize()) {
    case 1:
      return f.template operator()<uint8_t>();
    case 4:
      return f.template operator()<uint32_t>();
    case 12:
      return f.template operator()<cv::Vec3f>();
    default:
      CV_Error(cv::Error::StsUnsupportedFormat, std::string(what) + ": 1, 4 or 12 bytes a pixel");
  }
}

}  // namespace

void DecimateImage(const cv::Mat& in, int step, cv::Mat* out) {
  if (step <= 1) {
    in.copyTo(*out);
    return;
  }
  out->create((in.rows + step - 1) / step, (in.cols + step - 1) / step, in.type());
  ForPixelType(in, "DecimateImage", [&]<typename T>() {
    for (int v = 0; v < out->rows; ++v) {
      const T* from = in.ptr<T>(v * step);
      T* to = out->ptr<T>(v);
      for (int u = 0; u < out->cols; ++u) to[u] = from[u * step];
    }
  });
}

void ExpandImage(const cv::Mat& in, int step, cv::Size size, cv::Mat* out) {
  CV_Assert(step >= 1 && in.rows == (size.height + step - 1) / step &&
            in.cols == (size.width + step - 1) / step);
  out->create(size, in.type());
  ForPixelType(in, "ExpandImage", [&]<typename T>() {
    for (int v = 0; v < out->rows; ++v) {
      const T* from = in.ptr<T>(v / step);
      T* to = out->ptr<T>(v);
      for (int u = 0; u < out->cols; ++u) to[u] = from[u / step];
    }
  });
}

namespace {

void CopyFrame(const TofFrame& from, int step, TofFrame* to) {
  to->sensor_id = from.sensor_id;
  to->cycle = from.cycle;
  to->trigger_ns = from.trigger_ns;
  to->exposure_start_ns = from.exposure_start_ns;
  to->exposure_end_ns = from.exposure_end_ns;
  to->ready_ns = from.ready_ns;
  to->integration_s = from.integration_s;
  to->flags = from.flags;
  DecimateImage(from.distance_m, step, &to->distance_m);
  DecimateImage(from.amplitude, step, &to->amplitude);
  DecimateImage(from.intensity, step, &to->intensity);
}

void CopyResult(const CameraResult& from, int step, CameraResult* to) {
  to->sensor_id = from.sensor_id;
  to->cycle = from.cycle;
  DecimateImage(from.distance_m, step, &to->distance_m);
  DecimateImage(from.dl_m, step, &to->dl_m);
  DecimateImage(from.classes, step, &to->classes);
  to->beam_range_m.assign(from.beam_range_m.begin(), from.beam_range_m.end());
  to->class_count = from.class_count;
}

}  // namespace

void CopyCycle(const engine::CycleSlot& slot, CycleSnapshot* out, int max_image_pixels) {
  out->valid = true;
  out->cycle = slot.cycle;
  out->timing = slot.timing;
  out->options = slot.options;
  out->frames.resize(slot.frames.size());
  out->results.resize(slot.results.size());
  for (int i = 0; i < slot.camera_count(); ++i) {
    const cv::Mat& d = slot.frames[i].distance_m;
    // A camera that has not delivered yet has no image, and so no step but 1.
    const int step = d.empty() ? 1 : ImageStep(d.cols, d.rows, max_image_pixels);
    if (i < kMaxCameras) out->image_step[i] = step;
    CopyFrame(slot.frames[i], step, &out->frames[i]);
    CopyResult(slot.results[i], step, &out->results[i]);
  }
  out->frame_ok = slot.frame_ok;
  out->laser.cycle = slot.laser.cycle;
  out->laser.stamp_ns = slot.laser.stamp_ns;
  out->laser.angle_min_rad = slot.laser.angle_min_rad;
  out->laser.angle_increment_rad = slot.laser.angle_increment_rad;
  out->laser.range_max_m = slot.laser.range_max_m;
  out->laser.ranges_m.assign(slot.laser.ranges_m.begin(), slot.laser.ranges_m.end());
  out->laser_ok = slot.laser_ok;
  out->truth.valid = slot.truth.valid;
  out->truth.hazard_range_m.assign(slot.truth.hazard_range_m.begin(),
                                   slot.truth.hazard_range_m.end());
  const VirtualScan& s = slot.scan;
  VirtualScan& d = out->scan;
  d.cycle = s.cycle;
  d.stamp_ns = s.stamp_ns;
  d.angle_min_rad = s.angle_min_rad;
  d.angle_increment_rad = s.angle_increment_rad;
  d.range_max_m = s.range_max_m;
  d.laser_range_m.assign(s.laser_range_m.begin(), s.laser_range_m.end());
  d.tof_range_m.assign(s.tof_range_m.begin(), s.tof_range_m.end());
  d.tof_sensor.assign(s.tof_sensor.begin(), s.tof_sensor.end());
  d.range_m.assign(s.range_m.begin(), s.range_m.end());
  d.source.assign(s.source.begin(), s.source.end());
  d.degraded.assign(s.degraded.begin(), s.degraded.end());
  d.degraded_any = s.degraded_any;
  d.sources_out = s.sources_out;
  d.reaction_time_s = s.reaction_time_s;
  d.max_speed_mps = s.max_speed_mps;
  out->out_wall_ns = slot.out_wall_ns;
  out->latency_s = slot.latency_s;
  out->step_ns.assign(slot.step_ns.begin(), slot.step_ns.end());
}

void LatestSnapshotSink::RateWindow::Add(int64_t ns) {
  stamps_ns[count % kWindow] = ns;
  ++count;
}

double LatestSnapshotSink::RateWindow::RateHz() const {
  if (count < 2) return 0.0;
  const uint64_t n = std::min<uint64_t>(count, kWindow);
  const int64_t newest = stamps_ns[(count - 1) % kWindow];
  const int64_t oldest = stamps_ns[(count - n) % kWindow];
  return newest > oldest ? (n - 1) * 1e9 / static_cast<double>(newest - oldest) : 0.0;
}

LatestSnapshotSink::LatestSnapshotSink(uint64_t first_seq,
                                       std::chrono::nanoseconds min_copy_interval,
                                       int max_image_pixels)
    : writing_(&buffers_[0]),
      reading_(&buffers_[1]),
      ready_(&buffers_[2]),
      min_copy_interval_ns_(min_copy_interval.count()),
      max_image_pixels_(max_image_pixels),
      delivered_(first_seq) {}

void LatestSnapshotSink::Consume(const engine::CycleSlot& slot) {
  const int64_t now = slot.out_wall_ns;
  for (int i = 0; i <= kLaserSource; ++i) {
    const bool camera = i < kLaserSource;
    if (camera && i >= slot.camera_count()) continue;
    const bool ok = camera ? slot.frame_ok[i] : slot.laser_ok;
    SourceHealth& h = health_[i];
    h.expected_stamp_ns =
        camera ? slot.timing.camera[i].exposure_start_ns : slot.timing.laser_stamp_ns;
    h.used = ok;
    if (ok) {
      ++h.delivered;
      h.last_ok_wall_ns = now;
      h.last_ok_stamp_ns = camera ? slot.frames[i].exposure_start_ns : slot.laser.stamp_ns;
      h.fault = nodes::InputFault::kOk;
      source_rates_[i].Add(h.last_ok_stamp_ns);
    } else {
      ++h.failed;
      h.fault = camera ? slot.frame_fault[i] : slot.laser_fault;
    }
    h.rate_hz = source_rates_[i].RateHz();
  }
  cycle_rate_.Add(now);
  latency_.Record(static_cast<int64_t>(std::llround(slot.latency_s * 1e9)));
  ++delivered_;

  const uint64_t copies = copies_.load(std::memory_order_relaxed);
  // Copied: the first cycle, the last of a Run(), and one per interval; a cycle in between would
  // most likely be replaced by a newer one before a viewer looked.
  const bool copy =
      copies == 0 || slot.last_of_run || now - last_copy_wall_ns_ >= min_copy_interval_ns_;
  if (!copy) return;
  copies_.store(copies + 1, std::memory_order_relaxed);
  last_copy_wall_ns_ = now;
  const int64_t copy_start = SteadyNowNs();
  CopyCycle(slot, writing_, max_image_pixels_);
  copy_ns_.store(copy_ns_.load(std::memory_order_relaxed) + SteadyNowNs() - copy_start,
                 std::memory_order_relaxed);
  writing_->seq = delivered_;
  writing_->sources = health_;
  writing_->cycle_rate_hz = cycle_rate_.RateHz();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(writing_, ready_);
    fresh_ = true;
  }
}

const CycleSnapshot& LatestSnapshotSink::Latest() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fresh_) {
    std::swap(reading_, ready_);
    fresh_ = false;
  }
  return *reading_;
}

SnapshotViewerThread::SnapshotViewerThread(LatestSnapshotSink* sink, SnapshotViewer* viewer,
                                           double hz)
    : thread_([this, sink, viewer, hz] {
        const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(1.0 / hz));
        auto next = std::chrono::steady_clock::now();
        uint64_t seen = 0;
        while (!stop_.load()) {
          const CycleSnapshot& s = sink->Latest();
          if (s.valid && s.seq != seen) {
            seen = s.seq;
            if (viewer != nullptr) viewer->View(s);
            frames_.fetch_add(1);
          }
          timespec cpu{};
          clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
          cpu_ns_.store(int64_t{cpu.tv_sec} * 1'000'000'000 + cpu.tv_nsec);
          next += period;
          const auto now = std::chrono::steady_clock::now();
          if (next < now) next = now;  // fell behind: do not catch up in a burst
          std::this_thread::sleep_until(next);
        }
      }) {}

SnapshotViewerThread::~SnapshotViewerThread() {
  stop_.store(true);
  thread_.join();
}

}  // namespace tofguard::robot
