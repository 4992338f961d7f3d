#include "robot/scan_csv_sink.h"

#include <cerrno>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstring>

#include "core/yaml_reader.h"

namespace tofguard::robot {

ScanCsvSink::ScanCsvSink(const std::string& path, const LaserConfig& laser)
    : path_(path == "-" ? "standard output" : path), to_stdout_(path == "-") {
  file_ = to_stdout_ ? stdout : std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw ConfigError(path + ": cannot open for writing: " + std::strerror(errno));
  }
  std::fputs("cycle,stamp_ns", file_);
  for (int i = 0; i < laser.beams; ++i) {
    std::fprintf(file_, ",r_%.1fdeg", laser.BeamAngle(i) * 180.0 / M_PI);
  }
  std::fputc('\n', file_);
}

ScanCsvSink::~ScanCsvSink() {
  if (file_ != nullptr && !to_stdout_) std::fclose(file_);
}

void ScanCsvSink::Consume(const engine::CycleSlot& slot) {
  if (file_ == nullptr) return;
  int ok = std::fprintf(file_, "%" PRIu64 ",%" PRId64, slot.cycle, slot.scan.stamp_ns);
  // The shortest text that reads back as the same float ("inf", "-inf", "nan" included), so
  // the file holds the scan bit for bit.
  char text[32] = ",";
  for (float r : slot.scan.range_m) {
    const auto end = std::to_chars(text + 1, text + sizeof text - 1, r).ptr;
    *end = '\0';
    ok = std::fputs(text, file_);
  }
  if (std::fputc('\n', file_) == EOF || ok < 0) failed_ = true;
}

void ScanCsvSink::Close() {
  if (file_ == nullptr) return;
  const bool close_failed = (to_stdout_ ? std::fflush(file_) : std::fclose(file_)) != 0;
  file_ = nullptr;
  if (failed_ || close_failed) throw ConfigError(path_ + ": write failed");
}

}  // namespace tofguard::robot
