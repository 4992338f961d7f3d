// Writes one CSV row per cycle: cycle, stamp_ns, then the merged range of every beam in metres,
// exactly (the shortest text that reads back as the same float; REP-117: "inf" = nothing within
// range, "-inf" = too near to measure, "nan" = no reading). The header names the beams by
// angle in degrees. Called from the engine's serial delivery node.
#pragma once

#include <cstdio>
#include <string>

#include "engine/engine.h"

namespace tofguard::robot {

class ScanCsvSink : public engine::ScanSink {
 public:
  // Opens `path` for writing ("-": standard output, flushed but not closed by Close());
  // throws ConfigError naming the file if it cannot.
  ScanCsvSink(const std::string& path, const LaserConfig& laser);
  ~ScanCsvSink() override;
  ScanCsvSink(const ScanCsvSink&) = delete;
  ScanCsvSink& operator=(const ScanCsvSink&) = delete;

  void Consume(const engine::CycleSlot& slot) override;
  // Flushes and closes; throws ConfigError if anything failed to write.
  void Close();

 private:
  std::string path_;
  bool to_stdout_ = false;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

}  // namespace tofguard::robot
