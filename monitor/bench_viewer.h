// The monitor's per-snapshot CPU work without a window, for `tofguard bench --monitor`: what
// the GUI does with each new snapshot before OpenGL sees it (the camera images coloured and
// turned upright, the health model, the rolling plots' history). The texture upload and the
// drawing are not included: they need a GL context and run on the GUI thread, not the engine's.
#pragma once

#include <memory>

#include "engine/config.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::monitor {

std::unique_ptr<robot::SnapshotViewer> MakeMonitorViewer(const engine::RobotConfig& config);

}  // namespace tofguard::monitor
