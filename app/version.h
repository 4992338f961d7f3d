// What `tofguard --version` prints: the project's version (CMakeLists.txt's project()), the
// commit it was built from (git describe at build time; "unknown" outside a git checkout) and
// the build type.
#pragma once

#include <string>

namespace tofguard::app {

// "tofguard 0.1.0 (commit c23404b, Release)"
std::string VersionLine();

}  // namespace tofguard::app
