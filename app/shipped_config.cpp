#include "app/shipped_config.h"

#include <filesystem>
#include <system_error>

#include "core/yaml_reader.h"

namespace tofguard::app {

std::vector<std::string> ShippedConfigCandidates(const std::string& sub) {
  namespace fs = std::filesystem;
  std::vector<std::string> dirs = {"config/" + sub};
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path bin = exe.parent_path();
    dirs.push_back((bin / ".." / "config" / sub).lexically_normal().string());
    dirs.push_back(
        (bin / ".." / "share" / "tofguard" / "config" / sub).lexically_normal().string());
  }
  return dirs;
}

std::string FindShippedConfigDir(const std::string& sub, const std::string& option) {
  const std::vector<std::string> dirs = ShippedConfigCandidates(sub);
  std::string tried;
  for (const std::string& dir : dirs) {
    std::error_code error;
    if (std::filesystem::is_directory(dir, error)) return dir;
    tried += (tried.empty() ? "" : ", ") + dir;
  }
  throw ConfigError("cannot find config/" + sub + ": tried " + tried + "; give " + option + " DIR");
}

}  // namespace tofguard::app
