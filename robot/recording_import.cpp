#include "robot/recording_import.h"

#include <stdlib.h>
#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include "core/yaml_reader.h"
#include "hw/camera_info.h"
#include "hw/recording_format.h"
#include "hw/trigger_chain.h"
#include "robot/floor_model_file.h"
#include "robot/recording_writer.h"

namespace tofguard::robot {

namespace fs = std::filesystem;
namespace rec = hw::recording;

namespace {

constexpr const char* kStampsHeader = "stamp_ns,distance,amplitude";
// The same with the optional intensity stream (signal plus ambient light).
constexpr const char* kStampsHeaderWithIntensity = "stamp_ns,distance,amplitude,intensity";
constexpr const char* kLaserHeader = "stamp_ns,ranges";
constexpr size_t kMaxStampsLineBytes = 8192;
// Stamps further than this from the time base are another clock's (or garbage): ~3 years.
constexpr int64_t kMaxSpanNs = int64_t{100000000} * 1000000000;

struct FrameInput {
  int line = 0;
  int64_t stamp_ns = 0;
  std::string distance_path;
  std::string amplitude_path;  // "" = none
  std::string intensity_path;  // "" = none
};

struct ScanInput {
  int line = 0;
  int64_t stamp_ns = 0;
  std::vector<float> ranges_m;  // empty: no scan
};

// A CSV file of another tool: a regular file (a FIFO would block, a directory fail deep in the
// stream), read line by line.
std::ifstream OpenInput(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError(path + ": " + what + ": no such file");
  if (!S_ISREG(st.st_mode)) throw ConfigError(path + ": " + what + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": " + what + ": cannot open: " + std::strerror(errno));
  return in;
}

void ExpectHeader(rec::LineReader& lines, const std::string& path, const char* header) {
  std::string line;
  if (!lines.Next(&line)) {
    throw ConfigError(path + ":1: expected the header '" + header + "', got an empty file");
  }
  if (line != header) {
    lines.Fail("expected the header '" + std::string(header) + "', got " + rec::QuoteField(line));
  }
}

int64_t ParseStamp(rec::LineReader& lines, std::string_view field, int column) {
  int64_t stamp = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), stamp);
  if (field.empty() || ec != std::errc() || end != field.data() + field.size()) {
    lines.Fail("column " + std::to_string(column) + " (stamp_ns): " + rec::QuoteField(field) +
               " is not an integer (nanoseconds)");
  }
  return stamp;
}

void CheckIncreasing(rec::LineReader& lines, int64_t stamp, int64_t previous, bool first) {
  if (!first && stamp <= previous) {
    lines.Fail("column 1 (stamp_ns): " + std::to_string(stamp) +
               (stamp == previous ? " repeats" : " is before") + " the previous row's " +
               std::to_string(previous) + " (rows must be in increasing stamp order)");
  }
}

bool IsRegularFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// FOLDER/stamps.csv. *amplitude and *intensity say whether the camera has those streams: a
// stream is the camera's in every row or in none, as a ROS camera's topics are.
std::vector<FrameInput> ReadStamps(const std::string& folder, const std::string& camera,
                                   bool* amplitude, bool* intensity) {
  const std::string path = folder + "/stamps.csv";
  std::ifstream in = OpenInput(path, "camera " + camera + "'s frame list");
  rec::LineReader lines(in, path, kMaxStampsLineBytes, true);
  std::string line;
  if (!lines.Next(&line)) {
    throw ConfigError(path + ":1: expected the header '" + kStampsHeader + "', got an empty file");
  }
  if (line != kStampsHeader && line != kStampsHeaderWithIntensity) {
    lines.Fail("expected the header '" + std::string(kStampsHeader) + "' (or '" +
               kStampsHeaderWithIntensity + "'), got " + rec::QuoteField(line));
  }
  const std::string header = line;
  const size_t columns = line == kStampsHeader ? 3 : 4;
  std::vector<FrameInput> frames;
  std::vector<std::string_view> f;
  bool* has[] = {nullptr, amplitude, intensity};
  *intensity = false;
  while (lines.Next(&line)) {
    rec::SplitFields(line, ',', &f);
    if (f.size() != columns) {
      lines.Fail("expected " + std::to_string(columns) + " columns (" + header + "), got " +
                 std::to_string(f.size()));
    }
    FrameInput frame;
    frame.line = lines.line_no();
    frame.stamp_ns = ParseStamp(lines, f[0], 1);
    CheckIncreasing(lines, frame.stamp_ns, frames.empty() ? 0 : frames.back().stamp_ns,
                    frames.empty());
    const char* names[] = {"distance", "amplitude", "intensity"};
    std::string* paths[] = {&frame.distance_path, &frame.amplitude_path, &frame.intensity_path};
    for (size_t k = 0; k + 1 < columns; ++k) {
      const std::string_view name = f[1 + k];
      const std::string column = "column " + std::to_string(2 + k) + " (" + names[k] + "): ";
      if (!name.empty()) {
        *paths[k] = name.front() == '/' ? std::string(name) : folder + "/" + std::string(name);
        if (!IsRegularFile(*paths[k])) {
          struct stat st {};
          lines.Fail(column + rec::QuoteField(name) +
                     (::stat(paths[k]->c_str(), &st) != 0 ? ": no such file ("
                                                          : ": not a regular file (") +
                     *paths[k] + ")");
        }
      } else if (k == 0) {
        lines.Fail(column + "empty; every frame needs a distance image");
      }
      if (k == 0) continue;
      if (frames.empty()) {
        *has[k] = !name.empty();
      } else if (name.empty() == *has[k]) {
        lines.Fail(column +
                   (name.empty() ? "empty, but given in the rows before"
                                 : "given, but empty in the rows before") +
                   " (a camera has a stream in every row or in none)");
      }
    }
    frames.push_back(std::move(frame));
  }
  if (frames.empty()) throw ConfigError(path + ": no frames (only the header)");
  return frames;
}

std::vector<ScanInput> ReadLaser(const std::string& path, int beams) {
  std::ifstream in = OpenInput(path, "--laser");
  rec::LineReader lines(in, path, rec::MaxLineBytes(beams), true);
  ExpectHeader(lines, path, kLaserHeader);
  std::vector<ScanInput> scans;
  std::vector<std::string_view> f;
  std::string line;
  while (lines.Next(&line)) {
    rec::SplitFields(line, ',', &f);
    if (f.size() != 2) {
      lines.Fail("expected 2 columns (" + std::string(kLaserHeader) +
                 ", the ranges separated by spaces), got " + std::to_string(f.size()));
    }
    ScanInput scan;
    scan.line = lines.line_no();
    scan.stamp_ns = ParseStamp(lines, f[0], 1);
    CheckIncreasing(lines, scan.stamp_ns, scans.empty() ? 0 : scans.back().stamp_ns, scans.empty());
    if (std::string problem = rec::ParseRangesField(f[1], beams, true, &scan.ranges_m);
        !problem.empty()) {
      lines.Fail("column 2 (" + problem + "; the robot's laser has " + std::to_string(beams) +
                 " beams)");
    }
    scans.push_back(std::move(scan));
  }
  if (scans.empty()) throw ConfigError(path + ": no scans (only the header)");
  return scans;
}

// The image size a PNG or TIFF file says it has, read from its header (before decoding, so a
// file claiming a huge image is refused without allocating it), or false.
bool HeaderSize(const std::vector<uint8_t>& b, int* width, int* height) {
  auto u16 = [&b](size_t at, bool little) -> uint32_t {
    return little ? b[at] | (b[at + 1] << 8) : (b[at] << 8) | b[at + 1];
  };
  auto u32 = [&b](size_t at, bool little) -> uint32_t {
    const uint32_t x0 = b[at], x1 = b[at + 1], x2 = b[at + 2], x3 = b[at + 3];
    return little ? x0 | (x1 << 8) | (x2 << 16) | (x3 << 24)
                  : (x0 << 24) | (x1 << 16) | (x2 << 8) | x3;
  };
  static constexpr uint8_t kPng[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (b.size() >= 24 && std::memcmp(b.data(), kPng, 8) == 0 &&
      std::memcmp(b.data() + 12, "IHDR", 4) == 0) {
    const uint32_t w = u32(16, false), h = u32(20, false);
    if (w > 1u << 20 || h > 1u << 20) return false;
    *width = static_cast<int>(w);
    *height = static_cast<int>(h);
    return true;
  }
  if (b.size() < 8 || !((b[0] == 'I' && b[1] == 'I') || (b[0] == 'M' && b[1] == 'M'))) {
    return false;
  }
  const bool little = b[0] == 'I';
  if (u16(2, little) != 42) return false;
  const uint32_t ifd = u32(4, little);
  if (ifd > b.size() || b.size() - ifd < 2) return false;
  const uint32_t entries = u16(ifd, little);
  int64_t w = -1, h = -1;
  for (uint32_t e = 0; e < entries; ++e) {
    const size_t at = ifd + 2 + size_t{12} * e;
    if (at + 12 > b.size()) return false;
    const uint32_t tag = u16(at, little), type = u16(at + 2, little);
    if (tag != 256 && tag != 257) continue;
    const uint32_t value = type == 3 ? u16(at + 8, little) : type == 4 ? u32(at + 8, little) : 0;
    (tag == 256 ? w : h) = value;
  }
  if (w <= 0 || h <= 0 || w > (1 << 20) || h > (1 << 20)) return false;
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return true;
}

const char* DepthName(int depth) {
  switch (depth) {
    case CV_8U:
      return "8-bit";
    case CV_8S:
      return "8-bit signed";
    case CV_16U:
      return "16-bit";
    case CV_16S:
      return "16-bit signed";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
  }
  return "unusual";
}

// Decodes one image file of a camera into floats as a ROS 2 camera does
// (hw/ros2/ros2_sensors.cpp): distance 32-bit float in metres (NaN, +/-inf, <= 0: no reading,
// NaN) or 16-bit in millimetres (0: NaN); amplitude 32-bit float or 16-bit raw units. Throws
// ConfigError "<where>: <file>: <problem>".
class ImageLoader {
 public:
  void Load(const std::string& where, const std::string& path, bool distance,
            const CameraIntrinsics& in, cv::Mat_<float>* out) {
    // (amplitude and intensity decode alike: raw units)
    auto fail = [&](const std::string& problem) {
      throw ConfigError(where + ": " + path + ": " + problem);
    };
    const size_t max_bytes = (size_t{1} << 20) + size_t{8} * in.width * in.height;
    if (std::string problem = rec::ReadFileBytes(path, max_bytes, &bytes_); !problem.empty()) {
      fail(problem);
    }
    int width = 0;
    int height = 0;
    if (!HeaderSize(bytes_, &width, &height)) fail("not a PNG or TIFF file");
    if (width != in.width || height != in.height) {
      fail("image is " + std::to_string(width) + "x" + std::to_string(height) + ", the camera's " +
           std::to_string(in.width) + "x" + std::to_string(in.height));
    }
    try {
      scratch_.release();
      const cv::Mat buffer(1, static_cast<int>(bytes_.size()), CV_8U, bytes_.data());
      cv::imdecode(buffer, cv::IMREAD_UNCHANGED, &scratch_);
    } catch (const std::exception& e) {
      fail(std::string("cannot decode: ") + e.what());
    }
    if (scratch_.empty()) fail("cannot decode (damaged or truncated)");
    if (scratch_.cols != in.width || scratch_.rows != in.height) {
      fail("decodes to " + std::to_string(scratch_.cols) + "x" + std::to_string(scratch_.rows) +
           ", the camera's " + std::to_string(in.width) + "x" + std::to_string(in.height));
    }
    const int type = scratch_.type();
    if (type != CV_32FC1 && type != CV_16UC1) {
      fail(std::string("a ") + DepthName(scratch_.depth()) + " image of " +
           std::to_string(scratch_.channels()) + " channel(s); " +
           (distance ? "distance must be single-channel 32-bit float (metres) or 16-bit "
                       "(millimetres)"
                     : "amplitude must be single-channel 32-bit float or 16-bit"));
    }
    out->create(in.height, in.width);
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    for (int v = 0; v < in.height; ++v) {
      float* dst = (*out)[v];
      if (type == CV_32FC1) {
        const float* src = scratch_.ptr<float>(v);
        for (int u = 0; u < in.width; ++u) {
          dst[u] = distance && !(std::isfinite(src[u]) && src[u] > 0.0f) ? kNaN : src[u];
        }
      } else {
        const uint16_t* src = scratch_.ptr<uint16_t>(v);
        for (int u = 0; u < in.width; ++u) {
          dst[u] = !distance ? static_cast<float>(src[u]) : src[u] == 0 ? kNaN : src[u] * 0.001f;
        }
      }
    }
  }

 private:
  std::vector<uint8_t> bytes_;
  cv::Mat scratch_;
};

// Where each input of one source goes: its cycle (seq) and its offset from the time the
// trigger chain expects it in that cycle.
struct Placement {
  int64_t seq = -1;  // -1: before the first cycle
  int64_t offset_ns = 0;
};

// The time the trigger chain expects source `camera`'s input (-1: the laser's scan) of cycle
// `seq`, on the recording's sensor clock: a frame's exposure start, the scan's stamp.
int64_t Expected(const hw::TriggerChain& chain, uint64_t seq, int camera) {
  const hw::CycleTiming t = chain.Timing(seq);
  return camera < 0 ? t.laser_stamp_ns : t.camera[camera].exposure_start_ns;
}

// The cycle whose expected time for the source is nearest to `stamp` (the input's clock, on
// which `base` is the sensor clock's 0). Throws for a stamp too far from the base to be the same
// clock's.
Placement Place(int64_t stamp, int64_t base, const hw::TriggerChain& chain, int camera,
                const std::string& where) {
  int64_t since = 0;
  if (__builtin_sub_overflow(stamp, base, &since) || since > kMaxSpanNs || since < -kMaxSpanNs) {
    throw ConfigError(where + ": stamp_ns " + std::to_string(stamp) + " is more than " +
                      std::to_string(kMaxSpanNs / 1000000000) + " s from the time base " +
                      std::to_string(base) + ": not the same clock?");
  }
  const double period_ns = chain.period_s() * 1e9;
  const int64_t seq =
      std::llround(static_cast<double>(since - Expected(chain, 0, camera)) / period_ns);
  Placement p;
  if (seq < 0) return p;
  p.seq = seq;
  p.offset_ns = since - Expected(chain, static_cast<uint64_t>(seq), camera);
  return p;
}

// Per cycle seq, the index of the input nearest to it; the rest are counted in *source.
template <typename Input>
std::map<int64_t, size_t> NearestPerCycle(const std::vector<Input>& inputs,
                                          const std::vector<Placement>& placed,
                                          ImportedSource* source) {
  std::map<int64_t, size_t> chosen;
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (placed[i].seq < 0) {
      ++source->outside;
      continue;
    }
    auto [it, fresh] = chosen.emplace(placed[i].seq, i);
    if (!fresh) {
      ++source->superseded;
      if (std::llabs(placed[i].offset_ns) < std::llabs(placed[it->second].offset_ns)) {
        it->second = i;
      }
    }
  }
  return chosen;
}

// Removes the temporary directory unless the import completed.
struct TempDir {
  std::string path;
  bool keep = false;
  ~TempDir() {
    if (keep || path.empty()) return;
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string KnownCameras(const engine::RobotConfig& config) {
  std::string names;
  for (const CameraConfig& c : config.cameras) names += (names.empty() ? "" : ", ") + c.name;
  return names;
}

int CameraIndex(const engine::RobotConfig& config, const std::string& name,
                const std::string& option) {
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    if (config.cameras[i].name == name) return static_cast<int>(i);
  }
  throw ConfigError(option + ": the robot has no camera '" + name +
                    "' (its cameras: " + KnownCameras(config) + ")");
}

}  // namespace

ImportSummary ImportRecording(const engine::RobotConfig& robot, const ImportOptions& options) {
  engine::RobotConfig config = robot;
  const size_t n = config.cameras.size();
  if (options.out_dir.empty()) throw ConfigError("--out: a directory name is needed");
  const fs::path out = fs::path(options.out_dir).lexically_normal();
  {
    std::error_code ec;
    if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec))) {
      throw ConfigError(options.out_dir + ": already exists" +
                        (fs::exists(out / "recording.yaml", ec) ? " and holds a recording" : "") +
                        "; import into a new directory");
    }
  }

  // The folders and CameraInfo files, by camera.
  std::vector<std::string> folders(n);
  std::vector<std::string> infos(n);
  for (const auto& [name, folder] : options.cameras) {
    const int i = CameraIndex(config, name, "--camera " + name + "=" + folder);
    if (!folders[i].empty()) throw ConfigError("--camera " + name + ": given twice");
    if (folder.empty()) throw ConfigError("--camera " + name + "=: no folder");
    folders[i] = folder;
  }
  for (size_t i = 0; i < n; ++i) {
    if (folders[i].empty()) {
      throw ConfigError("--camera " + config.cameras[i].name + "=FOLDER missing: the robot (" +
                        config.source + ") has the cameras " + KnownCameras(config) +
                        ", each needs its frames (use --config or --set to describe a robot "
                        "with fewer cameras)");
    }
  }
  for (const auto& [name, file] : options.camera_infos) {
    const int i = CameraIndex(config, name, "--camera-info " + name + "=" + file);
    if (!infos[i].empty()) throw ConfigError("--camera-info " + name + ": given twice");
    const hw::CameraInfoData info = hw::ParseCameraInfoYaml(ReadTextFile(file), file);
    if (std::string problem = hw::ApplyCameraInfo(info, &config.cameras[i].intrinsics);
        !problem.empty()) {
      throw ConfigError(file + ": " + problem);
    }
    infos[i] = file;
  }
  if (const std::string problem = config.Validate(); !problem.empty()) {
    throw ConfigError(config.source + (options.camera_infos.empty() ? "" : " with --camera-info") +
                      ": " + problem);
  }

  // Every input read and checked before anything is written.
  ImportSummary summary;
  summary.dir = options.out_dir;
  summary.rate_hz = config.rate_hz;
  summary.stamp_tolerance_s = config.engine.input.stamp_tolerance_s;
  std::vector<std::vector<FrameInput>> frames(n);
  summary.cameras.resize(n);
  for (size_t i = 0; i < n; ++i) {
    summary.cameras[i].name = config.cameras[i].name;
    summary.cameras[i].camera_info = infos[i];
    frames[i] = ReadStamps(folders[i], config.cameras[i].name, &summary.cameras[i].amplitude,
                           &summary.cameras[i].intensity);
    summary.cameras[i].rows = frames[i].size();
  }
  std::vector<ScanInput> scans;
  summary.laser.name = config.laser.name;
  if (!options.laser_csv.empty()) {
    scans = ReadLaser(options.laser_csv, config.laser.beams);
    summary.laser.rows = scans.size();
  }

  // The time base: the first laser scan (without a laser, the earliest frame) is its source's
  // input of cycle 0, at the time the trigger chain expects it there.
  const hw::TriggerChain chain(config.trigger, config.rate_hz, engine::IntegrationTimes(config));
  auto origin = [&chain](int64_t stamp, int camera, const std::string& where) {
    int64_t at = 0;
    if (__builtin_sub_overflow(stamp, Expected(chain, 0, camera), &at)) {
      throw ConfigError(where + ": stamp_ns " + std::to_string(stamp) + " is out of range");
    }
    return at;
  };
  int64_t base = std::numeric_limits<int64_t>::max();
  if (!scans.empty()) {
    base = origin(scans.front().stamp_ns, -1, options.laser_csv + ":2");
  } else {
    for (size_t i = 0; i < n; ++i) {
      base = std::min(base,
                      origin(frames[i].front().stamp_ns, static_cast<int>(i),
                             folders[i] + "/stamps.csv:" + std::to_string(frames[i].front().line)));
    }
  }
  summary.time_base_ns = base;

  std::vector<Placement> laser_placed;
  for (const ScanInput& s : scans) {
    laser_placed.push_back(
        Place(s.stamp_ns, base, chain, -1, options.laser_csv + ":" + std::to_string(s.line)));
  }
  const std::map<int64_t, size_t> laser_of = NearestPerCycle(scans, laser_placed, &summary.laser);
  std::vector<std::map<int64_t, size_t>> frame_of(n);
  std::vector<std::vector<Placement>> frame_placed(n);
  for (size_t i = 0; i < n; ++i) {
    for (const FrameInput& f : frames[i]) {
      frame_placed[i].push_back(Place(f.stamp_ns, base, chain, static_cast<int>(i),
                                      folders[i] + "/stamps.csv:" + std::to_string(f.line)));
    }
    frame_of[i] = NearestPerCycle(frames[i], frame_placed[i], &summary.cameras[i]);
  }
  // The cycles: the laser's, or every cycle some camera has a frame for.
  std::vector<int64_t> cycles;
  if (!scans.empty()) {
    for (const auto& [seq, index] : laser_of) cycles.push_back(seq);
  } else {
    for (const auto& cam : frame_of) {
      for (const auto& [seq, index] : cam) cycles.push_back(seq);
    }
    std::sort(cycles.begin(), cycles.end());
    cycles.erase(std::unique(cycles.begin(), cycles.end()), cycles.end());
  }
  for (size_t i = 0; i < n; ++i) {
    for (const auto& [seq, index] : frame_of[i]) {
      if (!std::binary_search(cycles.begin(), cycles.end(), seq)) ++summary.cameras[i].outside;
    }
  }

  std::optional<engine::FloorModels> models;
  if (!config.floor_calibration.file.empty()) {
    models = LoadFloorModels(config.floor_calibration.file, config);
  }

  // Written under a temporary name next to DIR, renamed when whole.
  if (out.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(out.parent_path(), ec);
    if (ec) throw ConfigError(options.out_dir + ": cannot create its parent: " + ec.message());
  }
  std::string pattern = out.string() + ".import-XXXXXX";
  TempDir temp;
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw ConfigError(options.out_dir + ": cannot create " + pattern + ": " + std::strerror(errno));
  }
  temp.path = pattern;
  engine::RobotConfig recorded = config;
  recorded.source = "tofguard import (robot " + config.source + ")";
  RecordingFiles files(temp.path, recorded, models ? &*models : nullptr, false);

  ImageLoader loader;
  RecordedCycle cycle;
  cycle.frames.resize(n);
  const int64_t tolerance_ns = std::llround(summary.stamp_tolerance_s * 1e9);
  auto note_offset = [tolerance_ns](int64_t offset, ImportedSource* s) {
    ++s->used;
    s->max_offset_ns = std::max<int64_t>(s->max_offset_ns, std::llabs(offset));
    if (std::llabs(offset) > tolerance_ns) ++s->beyond_tolerance;
  };
  for (const int64_t seq : cycles) {
    const hw::CycleTiming timing = chain.Timing(static_cast<uint64_t>(seq));
    cycle.seq = static_cast<uint64_t>(seq);
    for (size_t i = 0; i < n; ++i) {
      ImportedSource& source = summary.cameras[i];
      const auto it = frame_of[i].find(seq);
      cycle.frame_ok[i] = it != frame_of[i].end();
      if (!cycle.frame_ok[i]) {
        ++source.empty_cycles;
        continue;
      }
      const FrameInput& input = frames[i][it->second];
      const int64_t offset = frame_placed[i][it->second].offset_ns;
      note_offset(offset, &source);
      const CameraConfig& camera = config.cameras[i];
      const std::string where = folders[i] + "/stamps.csv:" + std::to_string(input.line);
      TofFrame& frame = cycle.frames[i];
      loader.Load(where, input.distance_path, true, camera.intrinsics, &frame.distance_m);
      // Missing streams as a ROS 2 camera fills them (hw/ros2/ros2_sensors.cpp).
      if (source.amplitude) {
        loader.Load(where, input.amplitude_path, false, camera.intrinsics, &frame.amplitude);
      } else {
        frame.amplitude.create(frame.distance_m.size());
        frame.amplitude.setTo(1.0f);  // no amplitude: every finite pixel reliable
      }
      if (source.intensity) {
        loader.Load(where, input.intensity_path, false, camera.intrinsics, &frame.intensity);
      } else if (source.amplitude) {
        frame.amplitude.copyTo(frame.intensity);  // no ambient light in eq. 4.2
      } else {
        frame.intensity.create(frame.distance_m.size());
        frame.intensity.setTo(0.0f);
      }
      // The trigger chain's timing of this cycle, moved by the frame's offset from it: the
      // exposure start is the frame's stamp on the recording's clock.
      const hw::ExposureTiming& t = timing.camera[i];
      frame.sensor_id = camera.sensor_id;
      frame.cycle = cycle.seq;
      frame.trigger_ns = t.trigger_ns + offset;
      frame.exposure_start_ns = t.exposure_start_ns + offset;
      frame.exposure_end_ns = t.exposure_end_ns + offset;
      frame.ready_ns = t.ready_ns + offset;
      frame.integration_s = camera.integration_s;
      frame.flags = 0;
    }
    cycle.laser_ok = false;
    cycle.laser.stamp_ns = timing.laser_stamp_ns;
    if (const auto it = laser_of.find(seq); it != laser_of.end()) {
      const int64_t offset = laser_placed[it->second].offset_ns;
      note_offset(offset, &summary.laser);
      cycle.laser.stamp_ns += offset;
      cycle.laser.ranges_m = scans[it->second].ranges_m;
      cycle.laser_ok = !cycle.laser.ranges_m.empty();
    }
    if (!cycle.laser_ok) ++summary.laser.empty_cycles;
    if (std::string problem = files.Write(cycle); !problem.empty()) throw ConfigError(problem);
  }
  if (std::string problem = files.Close(); !problem.empty()) throw ConfigError(problem);
  if (std::rename(temp.path.c_str(), out.c_str()) != 0) {
    throw ConfigError(options.out_dir + ": cannot rename " + temp.path +
                      " to it: " + std::strerror(errno));
  }
  temp.keep = true;
  summary.cycles = cycles.size();
  if (!cycles.empty()) {
    summary.first_seq = static_cast<uint64_t>(cycles.front());
    summary.last_seq = static_cast<uint64_t>(cycles.back());
  }
  return summary;
}

}  // namespace tofguard::robot
