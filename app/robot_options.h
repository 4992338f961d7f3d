// The command-line options that choose the simulated robot and its world, shared by every
// command that builds one (run, and the monitor's snapshot and monitor), so that they read the
// same flags the same way.
#pragma once

#include "robot/simulated_robot.h"

namespace CLI {
class App;
}

namespace tofguard::app {

// Registers --config, --set and --scene on `command`, filling the matching fields of *options
// (which must outlive parsing).
void AddRobotOptions(CLI::App* command, robot::RunOptions* options);

}  // namespace tofguard::app
