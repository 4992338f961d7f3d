// The messages that flow through tofguard: camera frames, laser scans, per-camera results,
// ground truth and the virtual scan. Plain data, SI units, REP-103 frames, REP-117 ranges
// (NaN = no reading could be made, +inf = no return within range).
//
// These types are the shared vocabulary of nodes/, hw/, engine/ and monitor/; they live in
// the root namespace `tofguard` so that none of those layers has to name another.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

namespace tofguard {

inline constexpr double kSpeedOfLight_mps = 299792458.0;
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
inline constexpr float kInf = std::numeric_limits<float>::infinity();

// Unambiguous range of a continuous-wave ToF camera, L = c / (2 f_mod) (SPEC eq. 3.2/3.3).
constexpr double UnambiguousRange(double modulation_hz) {
  return kSpeedOfLight_mps / (2.0 * modulation_hz);
}

// Bits of TofFrame::flags.
enum FrameFlag : uint32_t {
  kFrameExposureOverlap = 1u << 0,  // another camera's exposure overlapped this one's
  kFrameSaturated = 1u << 1,        // at least one pixel saturated
};

// One depth frame of one ToF camera. Images are W x H as the sensor delivers them (after
// the SDK's mirroring). distance_m is the radial distance along each pixel's ray.
struct TofFrame {
  int sensor_id = -1;
  uint64_t cycle = 0;
  int64_t trigger_ns = 0;         // trigger edge, sensor clock
  int64_t exposure_start_ns = 0;  // first phase image starts
  int64_t exposure_end_ns = 0;    // last phase image ends
  int64_t ready_ns = 0;           // frame read out, ready signal high
  double integration_s = 0.0;     // per phase image
  uint32_t flags = 0;
  cv::Mat_<float> distance_m;  // NaN = no reading
  cv::Mat_<float> amplitude;   // raw sensor units (> 0 for a reading)
  cv::Mat_<float> intensity;   // raw sensor units: signal plus ambient light
};

// One scan of the horizontal 2D laser scanner, beam i at angle_min_rad + i * angle_increment_rad
// in the laser frame (REP-103, counter-clockwise; beam 0 on the right).
struct LaserScan {
  uint64_t cycle = 0;
  int64_t stamp_ns = 0;
  float angle_min_rad = 0.0f;
  float angle_increment_rad = 0.0f;
  float range_max_m = 0.0f;
  std::vector<float> ranges_m;  // +inf = no return within range_max_m, NaN = invalid reading
};

// Whether a laser beam is no measurement (REP-117): NaN, a negative range, or a finite range
// beyond range_max_m (when set), which no scanner measures; +inf (nothing within range) and
// -inf (too near to measure) are readings.
inline bool IsInvalidLaserRange(float range_m, float range_max_m) {
  return std::isnan(range_m) || (std::isfinite(range_m) &&
                                 (range_m < 0.0f || (range_max_m > 0.0f && range_m > range_max_m)));
}

// Per-pixel classification (SPEC §3 steps 3-5).
enum class PixelClass : uint8_t {
  kNoReturn = 0,    // no reading (NaN distance)
  kUnreliable = 1,  // dL above threshold, not used
  kFloor = 2,
  kObstacle = 3,  // above the floor: projected at its measured point
  kNegative = 4,  // reads beyond the floor (a drop): virtual obstacle at the expected floor point
};
inline constexpr int kPixelClassCount = 5;

// Output of one camera's processing chain for one cycle.
struct CameraResult {
  int sensor_id = -1;
  uint64_t cycle = 0;
  cv::Mat_<float> distance_m;  // smoothed distance, projected (and classified, see below)
  // With floor.amplitude_correction_below / _above, a floor model that has an amplitude slope
  // and a pixel beyond a margin: the smoothed distance corrected to the floor's calibrated
  // amplitude (nodes::CorrectAmplitude), which the classification compared instead of
  // distance_m; amplitude_corrected says whether it was.
  cv::Mat_<float> corrected_m;
  bool amplitude_corrected = false;
  cv::Mat_<float> dl_m;       // range uncertainty per pixel (eq. 4.2)
  cv::Mat_<uint8_t> classes;  // PixelClass per pixel
  // The frame's common range offset the floor window took out (floor.frame_offset_max_m; 0
  // without one).
  float frame_offset_m = 0.0f;
  // With projection.range_correction_above and a floor model with amplitudes: distance_m with
  // the bright obstacle pixels at their calibrated range (nodes::CorrectObstacleRanges), and
  // with hidden_obstacles the hidden obstacles' pixels at the range placed for them
  // (nodes::MarkHiddenObstacles), which the projection used instead of distance_m;
  // range_corrected says whether it was.
  cv::Mat_<float> projected_m;
  bool range_corrected = false;
  std::vector<float> beam_range_m;  // nearest ToF obstacle per laser beam, +inf = none
  // With temporal.pixel_support: the classes with the obstacle and drop pixels that have fewer
  // such neighbours made floor, and the nearest of the remaining (supported) ones per beam.
  cv::Mat_<uint8_t> supported_classes;
  std::vector<float> supported_beam_range_m;
  std::array<int, kPixelClassCount> class_count{};  // pixels per PixelClass
  // The configured floor test could not be used for this frame (a refused RANSAC plane) and the
  // simple distance test classified it instead.
  bool floor_fallback = false;
  // The camera's frame was missing or refused (or a step failed): beam_range_m is the blocked
  // placeholder, the near edge of its view (SPEC §8), and the merge flags those beams degraded.
  bool source_failed = false;
};

// Ground truth of the simulator for one cycle: per laser beam, the range from the laser
// origin to the nearest real hazard (+inf = none visible to any sensor).
struct GroundTruth {
  bool valid = false;
  std::vector<float> hazard_range_m;
  // Optional, per camera (in sensor order): the same ranges counting only the hazards that
  // camera can see (no laser plane; hw::SceneTruth says what that is); empty when the source
  // does not know them. Scores each camera's own beams (ScoreSink::camera_scores).
  std::vector<std::vector<float>> camera_hazard_range_m;
};

// The most ToF cameras a robot may have (the config's `cameras` list: 1 to this).
inline constexpr int kMaxCameras = 4;

// Which sensor determined a beam of the merged scan: the laser or camera i (kCamera0 + i).
enum class BeamSource : uint8_t { kNone = 0, kLaser = 1, kCamera0 = 2 };
inline BeamSource CameraSource(int camera) {
  return static_cast<BeamSource>(static_cast<int>(BeamSource::kCamera0) + camera);
}
// The camera index of a camera source, -1 for the laser or none.
inline int CameraOf(BeamSource source) {
  return static_cast<int>(source) >= static_cast<int>(BeamSource::kCamera0)
             ? static_cast<int>(source) - static_cast<int>(BeamSource::kCamera0)
             : -1;
}

// The virtual laser scan handed to the planner: per beam the laser's reading and the nearest
// ToF obstacle, plus the merged min-range view a plain-scan consumer reads.
//
// Fail-safe contract (SPEC §8, docs/safety.md): range_m is safe to read naively. It is never
// NaN; a beam whose source failed, is stale, was refused by the boundary checks or could not be
// measured carries a blocked placeholder (an obstacle at the near edge of that source's view:
// merge.laser_blocked_range_m for the laser, the camera's floor-view edge for a camera) and
// degraded[beam] = 1. degraded_any is set when any beam is degraded or any source is out, and
// max_speed_mps is then lowered (one camera out: engine.degraded_speed_factor) or 0 (both
// cameras or the laser out: stop).
// The robot's pose in its odometry frame (planar, REP 105's odom), as wheel odometry or a
// nav_msgs/Odometry gives it.
struct OdometryPose {
  bool valid = false;
  int64_t stamp_ns = 0;  // sensor clock
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // counter-clockwise (REP 103)
};

struct VirtualScan {
  uint64_t cycle = 0;
  int64_t stamp_ns = 0;  // laser stamp of this cycle, sensor clock
  float angle_min_rad = 0.0f;
  float angle_increment_rad = 0.0f;
  float range_max_m = 0.0f;
  std::vector<float> laser_range_m;  // as scanned (+inf = no return)
  std::vector<float> tof_range_m;    // nearest ToF obstacle over all cameras, +inf = none
  std::vector<int8_t> tof_sensor;    // sensor id that gave tof_range_m, -1 = none
  std::vector<float> range_m;        // min(laser, tof), the plain scan
  std::vector<BeamSource> source;    // who won range_m
  // Per beam, 1 where range_m may be a blocked placeholder for a failed, stale, refused or
  // unmeasured source (a NaN laser beam, or a beam in the view of a camera that is out), else 0.
  std::vector<uint8_t> degraded;
  // Per beam, 1 where range_m is an obstacle point the cameras no longer see, from the obstacle
  // memory (nodes/obstacle_memory.h), else 0.
  std::vector<uint8_t> remembered;
  bool degraded_any = false;  // any beam degraded, or any source out this cycle
  int sources_out = 0;        // sources (cameras and laser) missing or refused this cycle
  // Cycle period x temporal.confirm_cycles plus the end-to-end latency p99 of the recent cycles
  // (engine.reaction_window_cycles, this one included): the worst recently observed reaction.
  double reaction_time_s = 0.0;
  // Eq. 4.1 for that reaction time (speed governor), lowered while a source is out (above).
  double max_speed_mps = 0.0;
};

}  // namespace tofguard
