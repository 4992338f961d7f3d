#include "app/recording_run.h"

#include <ostream>

#include "app/stop_signal.h"
#include "core/yaml_reader.h"

namespace tofguard::app {

std::unique_ptr<robot::Replay> OpenRunReplay(const robot::RunOptions& options) {
  if (options.replay_dir.empty()) return nullptr;
  if (!options.scene_path.empty()) {
    throw ConfigError("--replay runs the recording's robot on its frames; --scene does not apply");
  }
  // --config and --preset give the processing; the recorded sensors stay.
  std::unique_ptr<robot::Replay> replay = robot::OpenReplay(options.replay_dir, options.overrides,
                                                            {options.config_path, options.preset});
  if (options.cycles_given && options.cycles > replay->cycles()) {
    throw ConfigError("--cycles " + std::to_string(options.cycles) + ": " + options.replay_dir +
                      " holds " + std::to_string(replay->cycles()) + " whole cycles");
  }
  if (replay->cycles() == 0) {
    throw ConfigError(options.replay_dir + "/laser.csv: the recording holds no whole cycle");
  }
  return replay;
}

uint64_t RunCycles(const robot::RunOptions& options, const robot::Replay* replay) {
  if (replay != nullptr && !options.cycles_given) return replay->cycles();
  return options.cycles;
}

std::unique_ptr<robot::RecordingWriter> StartRunRecording(const robot::RunOptions& options,
                                                          const engine::RobotConfig& config,
                                                          const engine::FloorModels* floor_models,
                                                          bool truth) {
  if (options.record_dir.empty()) return nullptr;
  if (!options.replay_dir.empty() && options.record_dir == options.replay_dir) {
    throw ConfigError("--record " + options.record_dir + ": that is the recording replayed");
  }
  robot::RecordingOptions recording;
  recording.backlog = options.record_backlog;
  if (options.record_when_full.empty()) {
    recording.when_full =
        options.realtime ? robot::WhenBacklogFull::kDrop : robot::WhenBacklogFull::kBlock;
  } else if (options.record_when_full == "block" || options.record_when_full == "drop") {
    recording.when_full = options.record_when_full == "block" ? robot::WhenBacklogFull::kBlock
                                                              : robot::WhenBacklogFull::kDrop;
  } else {
    throw ConfigError("--record-when-full: expected block or drop, got '" +
                      options.record_when_full + "'");
  }
  recording.truth = truth;
  return std::make_unique<robot::RecordingWriter>(options.record_dir, config, floor_models,
                                                  recording);
}

void PrintRecordReplay(const RecordReplayReport& r, std::ostream& out) {
  if (r.replay != nullptr) {
    const hw::RecordingIndex& index = *r.replay->index;
    out << "  replay " << r.replay->dir << ": " << index.cycles() << " whole cycles"
        << (index.has_truth() ? ", ground truth" : ", no ground truth") << "; frames skipped "
        << index.skipped_frames();
    if (index.skipped_frames() > 0) out << " (first: " << index.first_skip() << ")";
    out << "\n";
    for (const std::string& note : index.notes()) out << "    " << note << "\n";
  }
  if (r.recording) {
    const robot::RecordingStats& s = *r.recording;
    out << "  recording " << r.recorder->dir() << ": cycles written " << s.cycles_written
        << "  dropped (backlog full) " << s.dropped << "  lost after error " << s.lost_after_error
        << "  max backlog " << s.max_backlog_seen;
    out << "\n";
    if (!s.error.empty()) out << "  RECORDING STOPPED: " << s.error << "\n";
  }
  if (r.stop_signal != 0) {
    out << "  stopped early by " << StopSignalName(r.stop_signal)
        << " (the cycles in flight were finished)\n";
  }
}

void AddRecordReplayJson(const RecordReplayReport& r, nlohmann::json* summary) {
  if (r.replay != nullptr) {
    const hw::RecordingIndex& index = *r.replay->index;
    (*summary)["replay"] = {{"dir", r.replay->dir},
                            {"cycles", index.cycles()},
                            {"cut_cycles", index.cut_cycles()},
                            {"ground_truth", index.has_truth()},
                            {"skipped_frames", index.skipped_frames()},
                            {"first_skip", index.first_skip()},
                            {"notes", index.notes()}};
  }
  if (r.recording) {
    const robot::RecordingStats& s = *r.recording;
    (*summary)["recording"] = {{"dir", r.recorder->dir()},
                               {"cycles_written", s.cycles_written},
                               {"dropped", s.dropped},
                               {"lost_after_error", s.lost_after_error},
                               {"max_backlog_seen", s.max_backlog_seen},
                               {"error", s.error}};
  }
  (*summary)["stopped_by"] = r.stop_signal != 0 ? StopSignalName(r.stop_signal) : "";
}

}  // namespace tofguard::app
