#include "nodes/floor_classifier.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tofguard::nodes {

const char* FloorMethodName(FloorMethod method) {
  switch (method) {
    case FloorMethod::kSimple:
      return "simple";
    case FloorMethod::kCalibrated:
      return "calibrated";
    case FloorMethod::kRansac:
      return "ransac";
    case FloorMethod::kSlope:
      return "slope";
  }
  return "?";
}

bool ParseFloorMethod(const std::string& name, FloorMethod* method) {
  for (FloorMethod m : {FloorMethod::kSimple, FloorMethod::kCalibrated, FloorMethod::kRansac,
                        FloorMethod::kSlope}) {
    if (name == FloorMethodName(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

bool NeedsFloorModel(FloorMethod method) {
  return method == FloorMethod::kCalibrated || method == FloorMethod::kSlope;
}

FloorOptions WindowForHeight(const FloorOptions& floor, double min_object_height_m,
                             double camera_height_m) {
  FloorOptions f = floor;
  if (min_object_height_m > 0.0 && camera_height_m > 0.0) {
    f.threshold = std::clamp(min_object_height_m / camera_height_m, FloorOptions::kMinThreshold,
                             FloorOptions::kMaxThreshold);
  }
  return f;
}

FloorOutcome ClassifyFloor(FloorMethod method, const cv::Mat_<float>& distance_m,
                           const cv::Mat_<float>& dl_m, const FloorReference& reference,
                           const FloorOptions& floor_options, const RansacFloorOptions& ransac,
                           const SlopeFloorOptions& slope, const UncertaintyOptions& uncertainty,
                           uint64_t stream, RansacScratch* scratch, cv::Mat_<uint8_t>* classes) {
  if (reference.geometry == nullptr) throw std::invalid_argument("ClassifyFloor: no geometry");
  const FloorOptions floor = WindowForHeight(floor_options, reference.min_object_height_m,
                                             reference.geometry->origin_m.z());
  FloorOutcome out;
  out.used = method;
  switch (method) {
    case FloorMethod::kSimple:
      out.class_count = ClassifyFloorSimple(distance_m, dl_m, reference.geometry->floor_range_m,
                                            floor, uncertainty, classes);
      break;
    case FloorMethod::kCalibrated:
    case FloorMethod::kSlope:
      if (reference.calibrated_range_m == nullptr || reference.calibrated_range_m->empty()) {
        throw std::invalid_argument(std::string("floor method '") + FloorMethodName(method) +
                                    "' without a floor model");
      }
      out.class_count =
          ClassifyFloorSimple(distance_m, dl_m, *reference.calibrated_range_m, floor, uncertainty,
                              classes, reference.calibrated_noise, &out.frame_offset_m);
      if (method == FloorMethod::kSlope) {
        const auto incline = [&] {
          return AcceptDrivableInclines(distance_m, dl_m, *reference.geometry,
                                        *reference.calibrated_range_m, slope, floor,
                                        reference.calibrated_noise, uncertainty.threshold_m, stream,
                                        scratch, classes, &out.class_count, out.frame_offset_m);
        };
        out.incline = incline();
        // The offset once more without the incline's pixels (a ramp filling much of the view
        // reads short and draws the median with it), and with it the window and the incline,
        // when it moved by more than the median's 0.5 mm step. Near the ramp's foot, where the
        // incline is within the range noise of the floor, its pixels stay in: one round takes
        // most of the bias out, more rounds do not converge much further.
        if (out.incline.accepted && floor.frame_offset_max_m > 0.0) {
          MarkInclinePixels(distance_m, dl_m, *reference.geometry, *reference.calibrated_range_m,
                            slope, uncertainty.threshold_m, out.incline.plane, out.frame_offset_m,
                            &scratch->mask);
          const float offset = FrameFloorOffset(distance_m, dl_m, *reference.calibrated_range_m,
                                                floor, uncertainty, scratch->mask);
          if (std::abs(offset - out.frame_offset_m) > 1.5f * FloorOptions::kFrameOffsetStep) {
            out.frame_offset_m = offset;
            out.offset_reestimated = true;
            out.class_count =
                ClassifyFloorWindow(distance_m, dl_m, *reference.calibrated_range_m, floor,
                                    uncertainty, offset, classes, reference.calibrated_noise);
            out.incline = incline();
          }
        }
      }
      break;
    case FloorMethod::kRansac:
      out.fit = FitFloorPlane(distance_m, dl_m, *reference.geometry, ransac,
                              uncertainty.threshold_m, stream, scratch);
      if (out.fit.accepted) {
        // The fit keeps its inlier band; the classification's is the minimum height.
        RansacFloorOptions band = ransac;
        if (reference.min_object_height_m > 0.0) {
          band.inlier_distance_m = reference.min_object_height_m;
        }
        out.class_count = ClassifyFloorPlane(distance_m, dl_m, *reference.geometry, out.fit.plane,
                                             floor, band, uncertainty, classes);
      } else {
        // Not the floor where the mount says it is (a table top filling the view): this frame
        // is classified by the simple distance test instead, and the caller counts it.
        out.used = FloorMethod::kSimple;
        out.fell_back = true;
        out.class_count = ClassifyFloorSimple(distance_m, dl_m, reference.geometry->floor_range_m,
                                              floor, uncertainty, classes);
      }
      break;
  }
  return out;
}

}  // namespace tofguard::nodes
