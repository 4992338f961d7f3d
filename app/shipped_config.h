// Where the data shipped in config/ (scenes, courses) is found when a command is not run from
// the repository's root: evaluate's scene names, drive's course names.
#pragma once

#include <string>
#include <vector>

namespace tofguard::app {

// The directories config/<sub> is looked for in, in order: of the working directory (a
// checkout's root); beside the executable's directory (<repo>/build/tofguard: <repo>/config);
// of the install (<prefix>/bin/tofguard: <prefix>/share/tofguard/config, CMakeLists.txt's
// install rule).
std::vector<std::string> ShippedConfigCandidates(const std::string& sub);

// The first of ShippedConfigCandidates(sub) that is a directory. Throws ConfigError naming them
// all and `option`, which chooses one.
std::string FindShippedConfigDir(const std::string& sub, const std::string& option);

}  // namespace tofguard::app
