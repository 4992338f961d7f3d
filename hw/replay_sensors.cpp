#include "hw/replay_sensors.h"

#include <sys/stat.h>

#include <cstdio>
#include <exception>
#include <fstream>
#include <ios>
#include <tuple>
#include <utility>

#include "core/yaml_reader.h"

namespace tofguard::hw {

namespace {

using recording::FrameRow;
using recording::RangesRow;
using recording::Stream;

bool IsRegularFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

template <typename Read>
auto ReadCsvFile(const std::string& path, Read read) {
  // Checked first: opening a FIFO blocks until a writer comes, reading a directory fails deep in
  // the stream.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError(path + ": cannot open file");
  if (S_ISDIR(st.st_mode)) throw ConfigError(path + ": a directory, not a file");
  if (!S_ISREG(st.st_mode)) throw ConfigError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open file");
  bool cut_tail = false;
  try {
    auto rows = read(in, path, &cut_tail);
    return std::make_pair(std::move(rows), cut_tail);
  } catch (const std::ios_base::failure& e) {
    throw ConfigError(path + ": read error: " + e.what());
  }
}

// For each of `cycles`' seqs, the index of the row with that seq in `rows` (both in increasing
// seq), or -1. *orphans counts rows whose seq is no cycle's.
template <typename Row>
std::vector<int> MatchBySeq(const std::vector<RangesRow>& cycles, const std::vector<Row>& rows,
                            size_t* orphans) {
  std::vector<int> index(cycles.size(), -1);
  size_t r = 0;
  *orphans = 0;
  for (size_t c = 0; c < cycles.size(); ++c) {
    while (r < rows.size() && rows[r].seq < cycles[c].seq) {
      ++*orphans;
      ++r;
    }
    if (r < rows.size() && rows[r].seq == cycles[c].seq) index[c] = static_cast<int>(r++);
  }
  // Rows after the last laser row belong to a cycle the writer did not finish: not orphans.
  if (cycles.empty()) *orphans += rows.size() - r;
  return index;
}

}  // namespace

std::shared_ptr<RecordingIndex> RecordingIndex::Open(const RecordingLayout& layout) {
  if (const std::string problem = layout.scales.Validate(); !problem.empty()) {
    throw ConfigError(layout.dir + "/recording.yaml: " + problem);
  }
  for (size_t i = 0; i < layout.cameras.size(); ++i) {
    const std::string& name = layout.cameras[i].name;
    if (!recording::IsValidCameraName(name)) {
      throw ConfigError(layout.dir + "/robot.yaml: camera name '" + name +
                        "' cannot name a recording folder (1 to 64 of A-Z a-z 0-9 _ -)");
    }
    for (size_t j = 0; j < i; ++j) {
      if (layout.cameras[j].name == name) {
        throw ConfigError(layout.dir + "/robot.yaml: two cameras are named '" + name + "'");
      }
    }
  }
  std::shared_ptr<RecordingIndex> index(new RecordingIndex(layout));
  RecordingIndex& x = *index;
  const int beams = layout.laser.beams;

  const std::string laser_path = layout.dir + "/laser.csv";
  bool laser_cut = false;
  std::tie(x.scans_, laser_cut) =
      ReadCsvFile(laser_path, [beams](std::istream& in, const std::string& source, bool* cut) {
        return recording::ReadLaserCsv(in, source, beams, cut);
      });
  if (laser_cut) x.notes_.push_back(laser_path + ": last line unfinished (cut off), left out");

  for (size_t c = 0; c < layout.cameras.size(); ++c) {
    const std::string path = layout.dir + "/cameras/" + layout.cameras[c].name + "/frames.csv";
    auto [rows, cut] =
        ReadCsvFile(path, [](std::istream& in, const std::string& source, bool* cut_tail) {
          return recording::ReadFrameCsv(in, source, cut_tail);
        });
    if (cut) x.notes_.push_back(path + ": last line unfinished (cut off), left out");
    size_t orphans = 0;
    x.frame_of_cycle_.push_back(MatchBySeq(x.scans_, rows, &orphans));
    if (orphans > 0) {
      x.notes_.push_back(path + ": " + std::to_string(orphans) +
                         " row(s) of cycles without a laser.csv row ignored");
    }
    x.frames_.push_back(std::move(rows));
  }

  const std::string truth_path = layout.dir + "/truth.csv";
  struct stat truth_st {};
  if (::stat(truth_path.c_str(), &truth_st) == 0) {  // optional; if there, read (or refused)
    x.has_truth_ = true;
    bool cut = false;
    std::tie(x.truths_, cut) =
        ReadCsvFile(truth_path, [beams](std::istream& in, const std::string& source, bool* c) {
          return recording::ReadTruthCsv(in, source, beams, c);
        });
    if (cut) x.notes_.push_back(truth_path + ": last line unfinished (cut off), left out");
    size_t orphans = 0;
    x.truth_of_cycle_ = MatchBySeq(x.scans_, x.truths_, &orphans);
  }

  // A crash leaves the last cycle part-written: drop trailing cycles until one is whole.
  while (!x.scans_.empty() && !x.CycleIsWhole(x.scans_.size() - 1)) {
    x.scans_.pop_back();
    for (std::vector<int>& cam : x.frame_of_cycle_) cam.pop_back();
    if (x.has_truth_) x.truth_of_cycle_.pop_back();
    ++x.cut_cycles_;
  }
  if (x.cut_cycles_ > 0) {
    x.notes_.push_back(std::to_string(x.cut_cycles_) +
                       " trailing cycle(s) not whole (cut off), left out");
  }
  return index;
}

bool RecordingIndex::CycleIsWhole(size_t cycle) const {
  for (size_t c = 0; c < frames_.size(); ++c) {
    const FrameRow* row = frame(static_cast<int>(c), cycle);
    if (row == nullptr) return false;
    if (row->flags & recording::kFlagNoFrame) continue;
    for (Stream s : recording::kStreams) {
      if (!IsRegularFile(FramePath(static_cast<int>(c), row->seq, s))) return false;
    }
  }
  return true;
}

uint64_t RecordingIndex::SensorCycle(uint64_t cycle) const {
  if (scans_.empty()) return cycle;
  if (cycle < scans_.size()) return scans_[cycle].seq;
  return scans_.back().seq + (cycle - (scans_.size() - 1));
}

const FrameRow* RecordingIndex::frame(int camera, size_t cycle) const {
  if (camera < 0 || camera >= static_cast<int>(frames_.size()) || cycle >= scans_.size()) {
    return nullptr;
  }
  const int i = frame_of_cycle_[camera][cycle];
  return i < 0 ? nullptr : &frames_[camera][i];
}

const RangesRow* RecordingIndex::truth(size_t cycle) const {
  if (!has_truth_ || cycle >= truth_of_cycle_.size()) return nullptr;
  const int i = truth_of_cycle_[cycle];
  return i < 0 ? nullptr : &truths_[i];
}

std::string RecordingIndex::FramePath(int camera, uint64_t seq, Stream stream) const {
  return layout_.dir + "/cameras/" + layout_.cameras[camera].name + "/" +
         recording::FrameFileName(seq, stream, layout_.format_version);
}

void RecordingIndex::CountSkip(Skip kind, const std::string& problem) {
  skipped_.fetch_add(1, std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(first_mutex_);
    if (first_skip_.empty()) first_skip_ = problem;
  }
  if (!logged_[static_cast<int>(kind)].exchange(true)) {
    std::fprintf(stderr, "tofguard: replay: %s (frames like it are counted, not shown)\n",
                 problem.c_str());
  }
}

std::string RecordingIndex::first_skip() const {
  std::lock_guard<std::mutex> lock(first_mutex_);
  return first_skip_;
}

ReplayTofCamera::ReplayTofCamera(std::shared_ptr<RecordingIndex> index, int camera)
    : index_(std::move(index)),
      camera_(camera),
      config_(index_->layout().cameras.at(camera)),
      integration_s_(config_.integration_s) {}

bool ReplayTofCamera::Load(uint64_t seq, Stream stream, cv::Mat_<float>* image) {
  const std::string path = index_->FramePath(camera_, seq, stream);
  const CameraIntrinsics& in = config_.intrinsics;
  const recording::Scales& scales = index_->layout().scales;
  std::string problem =
      recording::ReadFileBytes(path, recording::MaxPngBytes(in.width, in.height), &bytes_);
  if (problem.empty() && index_->layout().format_version == 1) {
    const double scale = stream == Stream::kDistance    ? scales.distance_per_m
                         : stream == Stream::kAmplitude ? scales.amplitude
                                                        : scales.intensity;
    problem = recording::DecodePng16(bytes_.data(), bytes_.size(), in.width, in.height, scale,
                                     stream == Stream::kDistance, &scratch_, image);
  } else if (problem.empty()) {
    problem = recording::DecodeTiff32(bytes_.data(), bytes_.size(), in.width, in.height, &scratch_,
                                      image);
  }
  if (problem.empty()) return true;
  index_->CountSkip(RecordingIndex::Skip::kBadFile, path + ": " + problem);
  return false;
}

bool ReplayTofCamera::Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) {
  try {
    if (cycle >= index_->cycles()) {
      index_->CountSkip(RecordingIndex::Skip::kBeyondEnd,
                        "camera " + config_.name + ": cycle " + std::to_string(cycle) +
                            " is past the recording's " + std::to_string(index_->cycles()));
      return false;
    }
    const FrameRow* row = index_->frame(camera_, cycle);
    if (row == nullptr) {
      index_->CountSkip(RecordingIndex::Skip::kNoRow,
                        index_->layout().dir + "/cameras/" + config_.name +
                            "/frames.csv: no row for seq " + std::to_string(index_->seq(cycle)));
      return false;
    }
    if (row->flags & recording::kFlagNoFrame) return false;  // as it happened
    if (!Load(row->seq, Stream::kDistance, &frame->distance_m) ||
        !Load(row->seq, Stream::kAmplitude, &frame->amplitude) ||
        !Load(row->seq, Stream::kIntensity, &frame->intensity)) {
      return false;
    }
    frame->sensor_id = config_.sensor_id;
    frame->cycle = cycle;
    frame->trigger_ns = timing.trigger_ns;
    frame->exposure_start_ns = row->exposure_start_ns;
    frame->exposure_end_ns = row->exposure_end_ns;
    frame->ready_ns = row->stamp_ns;
    frame->integration_s = row->integration_us * 1e-6;
    frame->flags = row->flags;
    return true;
  } catch (const std::exception& e) {
    index_->CountSkip(RecordingIndex::Skip::kBadFile, "camera " + config_.name + ": " + e.what());
    return false;
  }
}

ReplayLaser::ReplayLaser(std::shared_ptr<RecordingIndex> index) : index_(std::move(index)) {}

bool ReplayLaser::Acquire(uint64_t cycle, int64_t /*stamp_ns*/, LaserScan* scan) {
  if (cycle >= index_->cycles()) return false;
  const RangesRow& row = index_->scan(cycle);
  if (row.ranges_m.empty()) return false;  // the recorded laser delivered nothing
  try {
    scan->ranges_m.assign(row.ranges_m.begin(), row.ranges_m.end());
  } catch (const std::exception&) {
    return false;
  }
  const LaserConfig& config = index_->layout().laser;
  scan->cycle = cycle;
  scan->stamp_ns = row.stamp_ns;
  scan->angle_min_rad = static_cast<float>(config.first_angle_rad);
  scan->angle_increment_rad = static_cast<float>(config.angle_step_rad);
  scan->range_max_m = static_cast<float>(config.max_range_m);
  return true;
}

ReplayTruth::ReplayTruth(std::shared_ptr<RecordingIndex> index) : index_(std::move(index)) {}

void ReplayTruth::Fill(uint64_t cycle, GroundTruth* truth) {
  const RangesRow* row = cycle < index_->cycles() ? index_->truth(cycle) : nullptr;
  if (row == nullptr) {
    truth->valid = false;
    return;
  }
  truth->valid = true;
  truth->hazard_range_m.assign(row->ranges_m.begin(), row->ranges_m.end());
}

}  // namespace tofguard::hw
