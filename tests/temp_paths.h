// Scratch paths for the command-line tests: under the temporary directory, named after the test
// program's `prefix`, its pid and `name`, emptied when handed out and removed with everything
// below them when the program ends; and reading a file back whole.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace tofguard::test {

inline std::string TempPath(const std::string& prefix, const std::string& name) {
  struct Made {
    ~Made() {
      std::error_code ec;
      for (const std::filesystem::path& path : paths) std::filesystem::remove_all(path, ec);
    }
    std::vector<std::filesystem::path> paths;
  };
  static Made made;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (prefix + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(path);
  made.paths.push_back(path);
  return path.string();
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace tofguard::test
