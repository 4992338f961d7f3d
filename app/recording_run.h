// The record and replay parts of `tofguard run` (app/run_command.h): their command-line checks, the
// recording writer and the replay set up from the options, and their lines in the summary.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "robot/recording_reader.h"
#include "robot/recording_writer.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

// The replay of --replay DIR, or null without it. Refuses options that do not apply to a replay
// (--config, --scene, --preset: the recording brings its robot and has no scene) and --cycles
// beyond the recording. Throws ConfigError.
std::unique_ptr<robot::Replay> OpenRunReplay(const robot::RunOptions& options);

// Cycles to run: --cycles, or when replaying without it, the recording's length.
uint64_t RunCycles(const robot::RunOptions& options, const robot::Replay* replay);

// The writer of --record DIR, or null without it. --record-when-full defaults to block in fast
// mode (the simulated clock waits anyway) and drop in real time (the live output must not
// wait for the disk). Throws ConfigError.
std::unique_ptr<robot::RecordingWriter> StartRunRecording(const robot::RunOptions& options,
                                                          const engine::RobotConfig& config,
                                                          const engine::FloorModels* floor_models,
                                                          bool truth);

struct RecordReplayReport {
  const robot::Replay* replay = nullptr;
  const robot::RecordingWriter* recorder = nullptr;
  std::optional<robot::RecordingStats> recording;  // when recording: after Close()
  int stop_signal = 0;                             // the signal that ended the run early, 0 = none
};

// The summary's lines for the replay, the recording and an early stop; nothing when none.
void PrintRecordReplay(const RecordReplayReport& report, std::ostream& out);
// The same as JSON keys "replay", "recording", "stopped_by" in *summary.
void AddRecordReplayJson(const RecordReplayReport& report, nlohmann::json* summary);

}  // namespace tofguard::app
