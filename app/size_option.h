// WIDTHxHEIGHT on the command line (bench --size, snapshot/monitor --size): decimal digits
// only, each side within the option's limits.
#pragma once

#include <string>
#include <utility>

namespace tofguard::app {

// Throws ConfigError naming `option` and the limits.
std::pair<int, int> ParseSize(const std::string& text, const std::string& option, int min_side,
                              int max_side);

}  // namespace tofguard::app
