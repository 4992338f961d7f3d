// The record and replay parts of `tofguard run` (engine/run.h): their command-line checks, the
// recording writer and the replay set up from the options, and their lines in the summary.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/recording_reader.h"
#include "engine/recording_writer.h"
#include "engine/run.h"

namespace tofguard::engine {

// The replay of --replay DIR, or null without it. Refuses options that do not apply to a replay
// (--config, --scene, --preset: the recording brings its robot and has no scene) and --cycles
// beyond the recording. Throws ConfigError.
std::unique_ptr<Replay> OpenRunReplay(const RunOptions& options);

// Cycles to run: --cycles, or when replaying without it, the recording's length.
uint64_t RunCycles(const RunOptions& options, const Replay* replay);

// The writer of --record DIR, or null without it. --record-when-full defaults to block in fast
// mode (the simulated clock waits anyway) and drop in real time (the live output must not
// wait for the disk). Throws ConfigError.
std::unique_ptr<RecordingWriter> StartRunRecording(const RunOptions& options,
                                                   const RobotConfig& config,
                                                   const FloorModels* floor_models, bool truth);

struct RecordReplayReport {
  const Replay* replay = nullptr;
  const RecordingWriter* recorder = nullptr;
  std::optional<RecordingStats> recording;  // when recording: after Close()
  int stop_signal = 0;                      // the signal that ended the run early, 0 = none
};

// The summary's lines for the replay, the recording and an early stop; nothing when none.
void PrintRecordReplay(const RecordReplayReport& report, std::ostream& out);
// The same as JSON keys "replay", "recording", "stopped_by" in *summary.
void AddRecordReplayJson(const RecordReplayReport& report, nlohmann::json* summary);

}  // namespace tofguard::engine
