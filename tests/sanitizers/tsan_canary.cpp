// A deliberate data race for scripts/tsan.sh, which requires ThreadSanitizer to report it: the
// engine's happens-before annotations (engine/tsan_annotations.h) restate oneTBB's hand-offs
// along each chain of the graph, and must not order the two camera chains, which really run at
// the same time. Here both cameras' Acquire(), run by the two acquire nodes of one cycle, count
// frames in one shared int with no synchronisation. Built only with -fsanitize=thread; exits 0
// (and the script fails) if the race went unreported.
#include <cstdio>
#include <vector>

#include "engine/config.h"
#include "engine/engine.h"
#include "hw/memory_sensors.h"
#include "robot/config_file.h"

namespace tofguard::engine {
using namespace tofguard::robot;
namespace {

// A camera that counts its acquisitions in an int it shares with the other camera.
class RacyCamera : public hw::TofCamera {
 public:
  RacyCamera(hw::TofCamera* camera, int* shared_frames)
      : camera_(camera), shared_frames_(shared_frames) {}
  const CameraConfig& config() const override { return camera_->config(); }
  void SetIntegrationTime(double seconds) override { camera_->SetIntegrationTime(seconds); }
  void SetFrameRate(double hz) override { camera_->SetFrameRate(hz); }
  void SetTriggerMode(hw::TriggerMode mode) override { camera_->SetTriggerMode(mode); }
  bool Acquire(uint64_t cycle, const hw::ExposureTiming& timing, TofFrame* frame) override {
    ++*shared_frames_;  // the race: the other camera's acquire node writes it too
    return camera_->Acquire(cycle, timing, frame);
  }

 private:
  hw::TofCamera* camera_;
  int* shared_frames_;
};

int RunCanary() {
  RobotConfig config = LoadRobotConfig("");
  config.processing.floor_method.assign(config.processing.floor_method.size(), nodes::FloorMethod::kSimple);
  // Cameras that deliver nothing (their views are reported blocked) and an empty laser scan:
  // the canary is about the graph, not the data.
  hw::MemoryTofCamera left_source(config.cameras[0], {});
  hw::MemoryTofCamera right_source(config.cameras[1], {});
  LaserScan scan;
  scan.ranges_m.assign(config.laser.beams, kInf);
  hw::MemoryLaser laser(config.laser, {scan});
  int shared_frames = 0;
  RacyCamera left(&left_source, &shared_frames);
  RacyCamera right(&right_source, &shared_frames);
  Engine engine(config, Sensors{{&left, &right}, &laser, nullptr}, RunSettings{2, false});
  engine.Run(500);
  std::printf("tsan canary: %d frames and no race reported\n", shared_frames);
  return 0;
}

}  // namespace
}  // namespace tofguard::engine

int main() { return tofguard::engine::RunCanary(); }
