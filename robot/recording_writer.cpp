#include "robot/recording_writer.h"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "core/yaml_reader.h"
#include "robot/config_file.h"
#include "robot/floor_model_file.h"

namespace tofguard::robot {

namespace fs = std::filesystem;
namespace rec = hw::recording;

namespace {

std::string Errno() { return std::strerror(errno); }

// Writes `bytes` to `path` under a temporary name first, so that `path` is either absent or
// whole, whatever happens meanwhile. Returns "" or the problem.
std::string WriteAtomically(const std::string& path, const void* bytes, size_t size) {
  const std::string temp = path + ".tmp";
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) return temp + ": cannot create: " + Errno();
  std::string problem;
  if (size > 0 && std::fwrite(bytes, 1, size, file) != size) problem = Errno();
  if (problem.empty() && std::fflush(file) != 0) problem = Errno();
  if (std::fclose(file) != 0 && problem.empty()) problem = Errno();
  if (problem.empty() && std::rename(temp.c_str(), path.c_str()) != 0) problem = Errno();
  if (!problem.empty()) {
    ::unlink(temp.c_str());
    return path + ": write failed: " + problem;
  }
  return "";
}

RecordingFiles::CsvFile OpenCsv(const std::string& path, const char* header) {
  RecordingFiles::CsvFile file(std::fopen(path.c_str(), "wb"));
  if (!file) throw ConfigError(path + ": cannot open for writing: " + Errno());
  if (std::fputs(header, file.get()) < 0 || std::fputc('\n', file.get()) == EOF ||
      std::fflush(file.get()) != 0) {
    throw ConfigError(path + ": write failed: " + Errno());
  }
  return file;
}

std::string ManifestYaml(const engine::RobotConfig& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format_version" << YAML::Value << rec::kFormatVersion;
  out << YAML::Key << "robot" << YAML::Value << "robot.yaml";
  out << YAML::Key << "preset" << YAML::Value << YAML::DoubleQuoted << config.preset;
  out << YAML::Key << "config_source" << YAML::Value << YAML::DoubleQuoted << config.source;
  out << YAML::EndMap;
  return "# tofguard recording: the format is docs/recording-format.md\n" +
         std::string(out.c_str()) + "\n";
}

// The writer is background work: as SCHED_BATCH it never preempts the engine's threads when
// it wakes (a normal thread woken by Consume's notify takes the delivery thread's core for the
// ~2 ms a cycle's PNGs take), and at nice 10 it yields to them under load. Neither needs
// privileges; if refused, the writer runs at normal priority.
void LowerThreadPriority() {
  sched_param param{};
  param.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
  setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
}

// `dir`, once the options are checked: the check comes before the files are made (in the
// constructor's initializer list).
const std::string& CheckedDir(const std::string& dir, const RecordingOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw ConfigError("--record " + dir + ": " + problem);
  }
  return dir;
}

}  // namespace

std::string RecordingOptions::Validate() const {
  if (backlog < 1 || backlog > 4096) {
    return "backlog " + std::to_string(backlog) + " is outside [1, 4096] cycles";
  }
  return "";
}

RecordingFiles::RecordingFiles(const std::string& dir, const engine::RobotConfig& config,
                               const engine::FloorModels* floor_models, bool truth)
    : dir_(dir), config_(config) {
  // One folder per camera: the config's rule that names differ, and names a folder can take.
  if (const std::string problem = config.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": " + problem);
  }
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    const std::string& name = config.cameras[i].name;
    if (!rec::IsValidCameraName(name)) {
      throw ConfigError(config.source + ": cameras[" + std::to_string(i) + "].name: '" + name +
                        "' cannot name a recording folder (1 to 64 of A-Z a-z 0-9 _ -)");
    }
  }
  for (const char* marker : {"recording.yaml", "laser.csv"}) {
    std::error_code ec;
    if (fs::exists(fs::path(dir) / marker, ec)) {
      throw ConfigError(dir + ": already holds a recording (" + marker +
                        "); record into a new directory");
    }
  }
  for (const CameraConfig& camera : config.cameras) {
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "cameras" / camera.name, ec);
    if (ec) throw ConfigError(dir + ": cannot create the recording directory: " + ec.message());
  }

  // The robot as recorded, complete in the file format. The preset and the floor model file
  // are resolved already (every option is written out; the models travel with the recording),
  // so the recording does not depend on files that may not be where it is replayed.
  engine::RobotConfig robot = config;
  robot.preset.clear();
  robot.floor_calibration.file.clear();
  const std::string robot_yaml =
      "# The robot configuration of the recorded run, every option written out (the format of\n"
      "# tofguard run --print-config). Read back with the robot config loader on replay.\n" +
      RobotConfigYaml(robot);
  if (std::string problem =
          WriteAtomically(dir + "/robot.yaml", robot_yaml.data(), robot_yaml.size());
      !problem.empty()) {
    throw ConfigError(problem);
  }
  if (floor_models != nullptr) {
    SaveFloorModels(*floor_models, dir + "/floor_models.yaml",
                    "the floor models of the recording (tofguard run --record, tofguard import)");
  }
  for (const CameraConfig& camera : config.cameras) {
    frames_csv_path_.push_back(dir + "/cameras/" + camera.name + "/frames.csv");
    frames_csv_.push_back(OpenCsv(frames_csv_path_.back(), rec::kFrameCsvHeader));
  }
  if (truth) {
    truth_csv_path_ = dir + "/truth.csv";
    truth_csv_ = OpenCsv(truth_csv_path_, rec::kTruthCsvHeader);
  }
  laser_csv_path_ = dir + "/laser.csv";
  laser_csv_ = OpenCsv(laser_csv_path_, rec::kLaserCsvHeader);
  const std::string manifest = ManifestYaml(config);
  if (std::string problem =
          WriteAtomically(dir + "/recording.yaml", manifest.data(), manifest.size());
      !problem.empty()) {
    throw ConfigError(problem);
  }
  line_.reserve(rec::MaxLineBytes(config.laser.beams));
}

RecordingWriter::RecordingWriter(const std::string& dir, const engine::RobotConfig& config,
                                 const engine::FloorModels* floor_models,
                                 const RecordingOptions& options)
    : dir_(dir),
      config_(config),
      options_(options),
      files_(CheckedDir(dir, options), config, floor_models, options.truth) {
  // Every entry's buffers sized and touched once here, so that Consume neither allocates nor
  // takes the page faults of first use.
  ring_.resize(options.backlog);
  for (RecordedCycle& e : ring_) {
    e.frames.resize(config.cameras.size());
    for (size_t c = 0; c < config.cameras.size(); ++c) {
      const CameraIntrinsics& in = config.cameras[c].intrinsics;
      for (cv::Mat_<float>* image :
           {&e.frames[c].distance_m, &e.frames[c].amplitude, &e.frames[c].intensity}) {
        image->create(in.height, in.width);
        image->setTo(0.0f);
      }
    }
    e.laser.ranges_m.assign(config.laser.beams, 0.0f);
    e.truth.hazard_range_m.assign(config.laser.beams, 0.0f);
  }
  writer_ = std::thread([this] { WriterLoop(); });
}

RecordingWriter::~RecordingWriter() { Close(); }

void RecordingWriter::Consume(const engine::CycleSlot& slot) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (closing_) return;
  if (!failed_ && size_ == ring_.size()) {
    if (options_.when_full == WhenBacklogFull::kDrop) {
      ++stats_.dropped;
      return;
    }
    not_full_.wait(lock, [this] { return size_ < ring_.size() || failed_; });
  }
  if (failed_) {
    ++stats_.lost_after_error;
    return;
  }
  // Only this thread adds entries and the writer only reads [head_, head_ + size_), so the entry
  // past them is filled without holding the lock.
  RecordedCycle& e = ring_[(head_ + size_) % ring_.size()];
  lock.unlock();
  e.seq = slot.cycle;
  for (int c = 0; c < static_cast<int>(config_.cameras.size()); ++c) {
    e.frame_ok[c] = slot.frame_ok[c];
    if (!slot.frame_ok[c]) continue;
    const TofFrame& src = slot.frames[c];
    TofFrame& dst = e.frames[c];
    dst.sensor_id = src.sensor_id;
    dst.cycle = src.cycle;
    dst.trigger_ns = src.trigger_ns;
    dst.exposure_start_ns = src.exposure_start_ns;
    dst.exposure_end_ns = src.exposure_end_ns;
    dst.ready_ns = src.ready_ns;
    dst.integration_s = src.integration_s;
    dst.flags = src.flags;
    src.distance_m.copyTo(dst.distance_m);  // no allocation: same size as preallocated
    src.amplitude.copyTo(dst.amplitude);
    src.intensity.copyTo(dst.intensity);
  }
  e.laser_ok = slot.laser_ok;
  e.laser.stamp_ns = slot.laser.stamp_ns;
  e.laser.ranges_m.assign(slot.laser.ranges_m.begin(), slot.laser.ranges_m.end());
  e.truth.valid = slot.truth.valid;
  e.truth.hazard_range_m.assign(slot.truth.hazard_range_m.begin(), slot.truth.hazard_range_m.end());
  lock.lock();
  ++size_;
  stats_.max_backlog_seen = std::max(stats_.max_backlog_seen, static_cast<int>(size_));
  lock.unlock();
  not_empty_.notify_one();
}

void RecordingWriter::WriterLoop() {
  LowerThreadPriority();
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    not_empty_.wait(lock, [this] { return size_ > 0 || closing_; });
    if (size_ == 0) return;  // closing and drained
    const RecordedCycle& e = ring_[head_];
    const bool write = !failed_;
    lock.unlock();
    std::string problem;
    if (write) {
      try {
        problem = files_.Write(e);
      } catch (const std::exception& ex) {
        problem = dir_ + ": " + ex.what();
      }
    }
    lock.lock();
    if (write && problem.empty()) {
      ++stats_.cycles_written;
    } else {
      ++stats_.lost_after_error;
    }
    if (!problem.empty()) {
      failed_ = true;
      stats_.error = problem;
      std::fprintf(stderr,
                   "tofguard: recording stopped: %s (the run goes on; %s is readable up to its "
                   "last whole cycle)\n",
                   problem.c_str(), dir_.c_str());
    }
    head_ = (head_ + 1) % ring_.size();
    --size_;
    not_full_.notify_one();
  }
}

std::string RecordingFiles::WriteRow(std::FILE* file, const std::string& path) {
  if (std::fwrite(line_.data(), 1, line_.size(), file) != line_.size() || std::fflush(file) != 0) {
    return path + ": write failed: " + Errno();
  }
  return "";
}

std::string RecordingFiles::Write(const RecordedCycle& e) {
  for (int c = 0; c < static_cast<int>(config_.cameras.size()); ++c) {
    rec::FrameRow row;
    row.seq = e.seq;
    if (e.frame_ok[c]) {
      const TofFrame& f = e.frames[c];
      const std::string folder = dir_ + "/cameras/" + config_.cameras[c].name + "/";
      for (rec::Stream s : rec::kStreams) {
        const cv::Mat_<float>& image = s == rec::Stream::kDistance    ? f.distance_m
                                       : s == rec::Stream::kAmplitude ? f.amplitude
                                                                      : f.intensity;
        const std::string path = folder + rec::FrameTiffName(e.seq, s);
        if (std::string problem = rec::EncodeTiff32(image, &tiff_); !problem.empty()) {
          return path + ": " + problem;
        }
        if (std::string problem = WriteAtomically(path, tiff_.data(), tiff_.size());
            !problem.empty()) {
          return problem;
        }
      }
      row.stamp_ns = f.ready_ns;
      row.exposure_start_ns = f.exposure_start_ns;
      row.exposure_end_ns = f.exposure_end_ns;
      row.integration_us = f.integration_s * 1e6;
      row.flags = f.flags & ~rec::kFlagNoFrame;
    } else {
      row.integration_us = config_.cameras[c].integration_s * 1e6;
      row.flags = rec::kFlagNoFrame;
    }
    if (!(row.integration_us > 0.0 && row.integration_us <= 1e6)) {
      row.integration_us = config_.cameras[c].integration_s * 1e6;
    }
    line_.clear();
    rec::AppendFrameRow(row, &line_);
    if (std::string problem = WriteRow(frames_csv_[c].get(), frames_csv_path_[c]);
        !problem.empty()) {
      return problem;
    }
  }
  const size_t beams = static_cast<size_t>(config_.laser.beams);
  if (truth_csv_ && e.truth.valid && e.truth.hazard_range_m.size() == beams) {
    line_.clear();
    rec::AppendTruthRow(e.seq, e.truth.hazard_range_m, &line_);
    if (std::string problem = WriteRow(truth_csv_.get(), truth_csv_path_); !problem.empty()) {
      return problem;
    }
  }
  // Last: the laser row makes the cycle part of the recording.
  line_.clear();
  const bool scan_ok = e.laser_ok && e.laser.ranges_m.size() == beams;
  rec::AppendLaserRow(e.seq, e.laser.stamp_ns, scan_ok ? &e.laser.ranges_m : nullptr, &line_);
  if (std::string problem = WriteRow(laser_csv_.get(), laser_csv_path_); !problem.empty()) {
    return problem;
  }
  return "";
}

std::string RecordingFiles::Close() {
  std::string problem;
  auto close = [&problem](CsvFile* file, const std::string& path) {
    if (*file && std::fclose(file->release()) != 0 && problem.empty()) {
      problem = path + ": write failed on close: " + Errno();
    }
  };
  for (size_t c = 0; c < frames_csv_.size(); ++c) close(&frames_csv_[c], frames_csv_path_[c]);
  close(&truth_csv_, truth_csv_path_);
  close(&laser_csv_, laser_csv_path_);
  return problem;
}

RecordingStats RecordingWriter::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return stats_;
    closing_ = true;
  }
  not_empty_.notify_one();
  not_full_.notify_all();
  if (writer_.joinable()) writer_.join();
  const std::string problem = files_.Close();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!problem.empty() && stats_.error.empty()) stats_.error = problem;
  closed_ = true;
  return stats_;
}

RecordingStats RecordingWriter::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace tofguard::robot
