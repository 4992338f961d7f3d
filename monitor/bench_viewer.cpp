#include "monitor/bench_viewer.h"

#include "monitor/dashboard.h"
#include "monitor/history.h"
#include "monitor/robot_view.h"
#include "monitor/source_health.h"

namespace tofguard::monitor {

namespace {

class MonitorViewer : public robot::SnapshotViewer {
 public:
  explicit MonitorViewer(const engine::RobotConfig& config)
      : rate_hz_(config.rate_hz), robot_(MakeRobotView(config)) {}
  void View(const robot::CycleSnapshot& s) override {
    MakeCameraImages(s, robot_, display_, &images_);
    health_ = ComputeHealth(s, rate_hz_, 0.0);
    history_.Record(s, rate_hz_);
  }

 private:
  double rate_hz_;
  RobotView robot_;
  MonitorOptions display_;
  CameraImages images_;
  HealthModel health_;
  MonitorHistory history_;
};

}  // namespace

std::unique_ptr<robot::SnapshotViewer> MakeMonitorViewer(const engine::RobotConfig& config) {
  return std::make_unique<MonitorViewer>(config);
}

}  // namespace tofguard::monitor
