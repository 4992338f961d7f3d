// Floor calibration (SPEC §3 step 4, thesis 4.5.5.2): before operation the robot stands in front
// of free, flat floor and averages N frames (15 in chapter 5) per pixel; the mean reading is
// then each pixel's expected floor distance d_T in place of the mount geometry's. That removes
// the camera's systematic errors (wiggling, amplitude bias, fixed pattern), which make an
// uncalibrated floor read 6-13 % short, so the floor window can shrink to 3-8 %.
//
// A model fits one camera as it was mounted and exposed: its id, resolution, pixel geometry
// (focal lengths, principal point, distortion), mount and integration time are recorded with
// it (FloorModelKey), and a model that does not match the
// camera it is given to is refused (robot/floor_model_file.h checks).
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "core/robot_model.h"

namespace tofguard::nodes {

// What a floor model was made with. Two keys match when the camera is the same one, exposed
// and mounted the same way: names, ids and sizes equal, integration time and modulation within
// 0.5 %, mount within 5 mm and 0.2 deg (a hand-measured mount, thesis Table 4.9, is not
// repeatable more finely; beyond that the floor readings move more than the 3 % window), and
// the same pixel geometry: focal lengths within 0.5 %, principal point within 0.5 px, each
// distortion coefficient within 0.001, rotation and mirroring equal. A ROS 2 camera's
// geometry comes from its CameraInfo, so a model made with other optics is refused there too.
struct FloorModelKey {
  std::string camera;
  int sensor_id = -1;
  int width = 0;
  int height = 0;
  // The pixel geometry as used (CameraIntrinsics::fx() etc., the fields of view resolved).
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  std::array<double, 5> distortion{};
  int rotation_deg = 0;
  bool mirror = false;
  Mount mount;
  double integration_s = 0.0;
  double modulation_hz = 0.0;

  static FloorModelKey Of(const CameraConfig& camera);
  // "" if `configured` may use a model made as *this, else what differs, e.g.
  // "mount pitch 40.0 deg in the model, 45.0 deg configured".
  std::string Mismatch(const FloorModelKey& configured) const;
};

struct FloorModel {
  FloorModelKey key;
  int frames = 0;  // frames averaged
  // Mean floor reading per pixel (the distance the classification compares, i.e. after
  // smoothing), NaN where calibration never saw a valid floor reading often enough.
  cv::Mat_<float> range_m;
  // Standard deviation of that pixel's readings over the frames, NaN where range_m is.
  cv::Mat_<float> sd_m;
  // Standard deviation of its reliable readings only (dL within the threshold: the ones the
  // floor test compares, smoothed; an unreliable reading is raw and far noisier), each frame's
  // common offset (FrameFloorOffset against the first frame: its jitter) taken out, NaN where
  // fewer than half of the frames had one. Empty when the frames came without dL (and in a
  // model file written before it was kept): the noise-aware window is then not used.
  cv::Mat_<float> reliable_sd_m;
  // The mean dL of those reliable readings, NaN where reliable_sd_m is, empty when it is: with
  // reliable_sd_m it gives the noise per metre of dL (FloorNoisePerDl).
  cv::Mat_<float> reliable_dl_m;
  // The mean natural log of the raw amplitude per pixel over the frames with a return (the
  // floor's brightness where it was calibrated), NaN where fewer than min_valid_share of them
  // had one; empty when the frames came without amplitude (and in older model files).
  cv::Mat_<float> log_amplitude;
  // The camera's range change per e-fold of amplitude, metres (negative: a darker surface reads
  // short), measured on the same floor under a darker card (EstimateAmplitudeSlope,
  // nodes/amplitude_correction.h); 0 when not measured: no amplitude correction.
  float amplitude_slope_m = 0.0f;

  int InvalidPixels() const;
};

// Accumulates frames of free floor into a model. One per camera; not thread-safe.
class FloorCalibrator {
 public:
  explicit FloorCalibrator(const FloorModelKey& key);

  // Adds one frame's distance image (the classification's input: smoothed). Every finite
  // reading counts, reliable or not: the mean of N noisy readings is good where one is not.
  // The size must be the key's (CV_Assert, throws cv::Exception otherwise).
  void Add(const cv::Mat_<float>& distance_m);
  // The same, and a reading with dl_m <= dl_threshold_m also counts toward reliable_sd_m. Either
  // every frame comes with dL or none does (CV_Assert on the sizes, throws cv::Exception).
  void Add(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m, double dl_threshold_m);
  // The same frame's raw amplitude, toward log_amplitude: after its Add, for every frame or for
  // none (CV_Assert on the size and the count, throws cv::Exception).
  void AddAmplitude(const cv::Mat_<float>& amplitude);
  int frames() const { return frames_; }

  // The model: a pixel with a finite reading in at least min_valid_share of the frames gets
  // their mean and sd, any other pixel NaN (never valid: handled conservatively, see
  // CalibratedFloorRange).
  FloorModel Finish(double min_valid_share = 0.5) const;

 private:
  FloorModelKey key_;
  int frames_ = 0;
  cv::Mat_<double> sum_, sum_sq_;
  cv::Mat_<int> count_;
  int reliable_frames_ = 0;      // frames that came with dL
  cv::Mat_<float> first_frame_;  // the reference of each frame's common offset
  cv::Mat_<double> reliable_sum_, reliable_sum_sq_, reliable_dl_sum_;
  cv::Mat_<int> reliable_count_;
  int amplitude_frames_ = 0;
  cv::Mat_<double> log_amplitude_sum_;
  cv::Mat_<int> amplitude_count_;
};

// The expected floor distance per pixel for the calibrated floor test: the model's mean
// reading, and for a pixel the model has no reading for, the mount geometry's d_T
// (geometric_floor_range_m). That fallback is the conservative choice: an uncalibrated floor
// reads short, so inside a calibrated (narrow) window such a pixel errs toward obstacle, never
// toward floor; treating it as unreliable would hide whatever stands there.
cv::Mat_<float> CalibratedFloorRange(const FloorModel& model,
                                     const cv::Mat_<float>& geometric_floor_range_m);

// The reference for a RELIABLE reading (FloorOptions::extrapolate_reference): CalibratedFloorRange,
// except at the pixels without a reliable_sd_m (reliable in fewer than half of the calibration
// frames: the dark far corners of the view). Their model range is the mean of raw, unsmoothed
// readings (an unreliable reading is not smoothed), while a reliable reading there is a 5 x 5
// mean over the valid pixels around it, which at the edge of the valid region are the nearer
// ones: the two differ by up to 10 % (the thesis's uncalibrated floor reads 6-13 % short; the
// raw far-corner mean only 2 %), so a reliable reading there, on a brighter floor, a ramp or a
// bright wall, looked like an obstacle. Such a pixel takes the mount geometry's d_T times the
// median calibrated / geometric ratio of the calibrated pixels (with a reliable_sd_m) nearest to
// it: those in the smallest square around it that holds at least kExtrapolationMinPixels of
// them. Without reliable_sd_m (a model kept without dL), or with fewer such pixels in the whole
// image, the same as CalibratedFloorRange. A pixel whose ray never meets the floor keeps its
// value (+inf).
inline constexpr int kExtrapolationMinPixels = 3;
cv::Mat_<float> ExtrapolatedFloorRange(const FloorModel& model,
                                       const cv::Mat_<float>& geometric_floor_range_m);

// The floor noise per pixel for the noise-aware window (FloorOptions::noise_sigmas): the RMS of
// the model's reliable_sd_m over the pixel's (2 radius + 1)^2 neighbourhood, of the pixels that
// have one. 15 frames give one pixel's sd only to about 20 %, and neighbours see
// nearly the same noise (the same floor, amplitude and smoothing), so the pool is the steadier
// estimate. NaN where no pixel of the neighbourhood has one; empty if the model has no
// reliable_sd_m. radius >= 0 (CV_Assert).
cv::Mat_<float> PooledFloorNoise(const FloorModel& model, int radius = 2);

// The floor noise per metre of dL, for a pixel that PooledFloorNoise has no noise for: one
// reliable in fewer than half of the calibration frames and with no such neighbour (the far
// corners, whose floor is too dark), which an object or a ramp can make reliable. The
// smoothed reading's noise follows the raw dL (eq. 4.2) divided by the root of the valid
// pixels its window averages; those pixels lie where that window is cut by unreliable
// neighbours and the image's edge, so the ratio is taken where the known pixels' is highest:
// the 95th percentile of reliable_sd_m / reliable_dl_m over the pixels that have both (the
// image border and the rim of the far corner's unreliable region). 0 (none) when the model has
// no reliable_dl_m or no such pixel.
float FloorNoisePerDl(const FloorModel& model);

// Relative floor error of a distance image against an expected floor range, over the pixels
// where both are finite: mean and max of |d - d_T| / d_T, and the mean signed (d - d_T) / d_T
// (negative = reads short). What the thesis's Tables 4.5-4.7 report.
struct RelativeFloorError {
  int pixels = 0;
  double mean_abs = 0.0;
  double max_abs = 0.0;
  double mean_signed = 0.0;
};
RelativeFloorError MeasureRelativeFloorError(const cv::Mat_<float>& distance_m,
                                             const cv::Mat_<float>& expected_range_m);

}  // namespace tofguard::nodes
