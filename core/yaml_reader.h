// Strict reading of YAML configuration: every key must be known, every value typed and in
// range. Errors name the file, the line, the key path and the problem, e.g.
//   robot.yaml:12: cameras[0].mount.z_m: expected a number, got 'abc'
// Used by the robot config, scenes and presets alike, so they fail the same way.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace tofguard {

// A configuration or input error a person can act on. what() is the complete message.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a YAML document may hold before it is parsed into a tree (about 500 bytes a value):
// configs, scenes and presets have hundreds of values; a floor model file's limits come from
// its cameras' sizes (robot/floor_model_file.cpp).
struct YamlLimits {
  size_t max_nodes = 100000;
  int max_depth = 64;
};
inline constexpr size_t kMaxConfigBytes = size_t{1} << 20;  // 1 MiB; real ones are a few kB

// Parses a YAML document; `source` names it in errors (a path or "<embedded default>"). A
// document beyond `limits` is refused, naming the line, before its tree is built.
YAML::Node ParseYaml(const std::string& text, const std::string& source,
                     const YamlLimits& limits = {});
// Reads a regular file of at most max_bytes; anything else (missing, a directory, a FIFO, a
// device, too large) is a ConfigError naming the path. Never blocks on a FIFO.
std::string ReadTextFile(const std::string& path, size_t max_bytes = kMaxConfigBytes);
YAML::Node LoadYamlFile(const std::string& path, size_t max_bytes = kMaxConfigBytes,
                        const YamlLimits& limits = {});

// A view of one YAML mapping that records which keys were read. Finish() rejects the rest,
// so a misspelled key is an error, never silently ignored.
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string source, std::string path);

  bool Has(const std::string& key) const;

  double Double(const std::string& key, double fallback, double min, double max);
  double RequiredDouble(const std::string& key, double min, double max);
  int Int(const std::string& key, int fallback, int min, int max);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  // One of `allowed`; the error lists them.
  std::string Choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed);
  // Angles are written in degrees in files (keys end in _deg); returned in radians.
  double AngleDeg(const std::string& key, double fallback_rad, double min_deg, double max_deg);
  std::vector<double> Doubles(const std::string& key, size_t count, double min, double max);
  // An image in a data file (a floor model's pixels): a list of `rows` lists of `cols`
  // numbers in [min, max], or ".nan" where a pixel has no value. Row-major into *out.
  void FloatRows(const std::string& key, int rows, int cols, double min, double max,
                 std::vector<float>* out);

  // The raw node at `key` (marked as read), for values of more than one shape.
  YAML::Node Raw(const std::string& key);
  // Nested mapping; an absent key gives an empty mapping (all defaults).
  YamlMap Map(const std::string& key);
  // A sequence of mappings; an absent key gives an empty list.
  std::vector<YamlMap> MapList(const std::string& key);

  // Throws for every key present but never read.
  void Finish() const;
  // Throws for the first key present that is not in `known`; lets a mapping report a typo
  // before it complains about a missing key the typo was meant to be.
  void RejectUnknown(const std::vector<std::string>& known) const;

  // An error at this mapping (or at `key` in it), in the standard format.
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node Value(const std::string& key);
  std::string KeyPath(const std::string& key) const;
  int LineOf(const YAML::Node& node) const;

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::vector<std::string> read_;
};

}  // namespace tofguard
