// A test camera's frame: every pixel of the configured size at one distance, amplitude and
// intensity, stamped as `cycle` exposed with `timing`, no flags.
#pragma once

#include <cstdint>

#include "core/robot_model.h"
#include "core/types.h"
#include "hw/sensors.h"

namespace tofguard::engine {

inline void FillUniformFrame(const CameraConfig& config, uint64_t cycle,
                             const hw::ExposureTiming& timing, float distance_m, float amplitude,
                             float intensity, TofFrame* frame) {
  const CameraIntrinsics& in = config.intrinsics;
  frame->distance_m.create(in.height, in.width);
  frame->amplitude.create(in.height, in.width);
  frame->intensity.create(in.height, in.width);
  frame->distance_m.setTo(distance_m);
  frame->amplitude.setTo(amplitude);
  frame->intensity.setTo(intensity);
  hw::StampFrame(config.sensor_id, cycle, timing, frame);
  frame->flags = 0;
}

}  // namespace tofguard::engine
