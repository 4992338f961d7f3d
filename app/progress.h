// The progress of a long job (evaluate, bench, calibrate-floor, drive) on a terminal: one line
// rewritten in place with '\r', "evaluate: 34/120 runs (28 %), 41 s left", cut to the
// terminal's width, cleared by Finish(). Nothing at all is written when the output is no
// terminal (a pipe, a file, CI), so that logs and captured output stay clean. Thread-safe:
// Update() may be called from several workers.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>

namespace tofguard::app {

// The columns of the terminal on `fd` (TIOCGWINSZ), 80 when unknown.
int TerminalWidth(int fd);

// `line` cut to fit a terminal `width` columns wide: at most width - 1 characters (a character
// in the last column makes some terminals wrap).
std::string FitToWidth(const std::string& line, int width);

// A time left in words: "41 s", "3 min 05 s", "2 h 04 min".
std::string TimeLeft(double seconds);

// "evaluate: 34/120 runs (28 %), 41 s left"; without the time left when it is negative
// (unknown) or the job is done.
std::string ProgressLine(const std::string& what, const std::string& unit, uint64_t done,
                         uint64_t total, double seconds_left);

class Progress {
 public:
  // Where the line goes; a test fakes the terminal and the clock.
  struct Output {
    std::FILE* file = stderr;
    bool terminal = false;  // false: write nothing
    int width = 80;
    std::function<double()> now_s;  // a monotonic clock, seconds; empty: steady_clock
    double min_interval_s = 0.2;    // updates closer together are skipped (not the last)
  };
  // On `file` when it is a terminal, as wide as it is.
  Progress(std::string what, std::string unit, std::FILE* file = stderr);
  Progress(std::string what, std::string unit, Output output);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Update(uint64_t done, uint64_t total);
  // Clears the line (if one was written); later updates write a new one.
  void Finish();

 private:
  double Now() const;

  const std::string what_;
  const std::string unit_;
  Output output_;
  std::mutex mutex_;
  // The first update: the time left is the mean time per unit since then (a job's set-up, before
  // its first unit, is no unit's).
  bool started_ = false;
  uint64_t start_done_ = 0;
  double start_s_ = 0.0;
  double last_print_s_ = -1.0;
  bool shown_ = false;
};

}  // namespace tofguard::app
