// The message of the ConfigError `f` throws, or "" if it throws none.
#pragma once

#include <functional>
#include <string>

#include "core/yaml_reader.h"

namespace tofguard::engine {
using namespace tofguard::robot;

inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tofguard::engine
