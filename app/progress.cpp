#include "app/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace tofguard::app {

int TerminalWidth(int fd) {
  winsize size{};
  if (::ioctl(fd, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

std::string FitToWidth(const std::string& line, int width) {
  const size_t most = width > 1 ? static_cast<size_t>(width - 1) : 0;
  return line.size() <= most ? line : line.substr(0, most);
}

std::string TimeLeft(double seconds) {
  const long s = std::max(0L, std::lround(seconds));
  char text[32];
  if (s < 60) {
    std::snprintf(text, sizeof text, "%ld s", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof text, "%ld min %02ld s", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld h %02ld min", s / 3600, s / 60 % 60);
  }
  return text;
}

std::string ProgressLine(const std::string& what, const std::string& unit, uint64_t done,
                         uint64_t total, double seconds_left) {
  const int percent = total > 0 ? static_cast<int>(100 * std::min(done, total) / total) : 0;
  std::string line = what + ": " + std::to_string(done) + "/" + std::to_string(total) + " " + unit +
                     " (" + std::to_string(percent) + " %)";
  if (done < total && seconds_left >= 0.0) line += ", " + TimeLeft(seconds_left) + " left";
  return line;
}

Progress::Progress(std::string what, std::string unit, std::FILE* file)
    : Progress(std::move(what), std::move(unit),
               Output{file, ::isatty(fileno(file)) == 1, TerminalWidth(fileno(file)), {}, 0.2}) {}

Progress::Progress(std::string what, std::string unit, Output output)
    : what_(std::move(what)), unit_(std::move(unit)), output_(std::move(output)) {}

Progress::~Progress() { Finish(); }

double Progress::Now() const {
  if (output_.now_s) return output_.now_s();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Progress::Update(uint64_t done, uint64_t total) {
  if (!output_.terminal) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = Now();
  if (!started_) {
    started_ = true;
    start_done_ = done;
    start_s_ = now;
  }
  if (done < total && last_print_s_ >= 0.0 && now - last_print_s_ < output_.min_interval_s) {
    return;
  }
  last_print_s_ = now;
  const double seconds_left =
      done > start_done_ && done <= total
          ? (now - start_s_) / static_cast<double>(done - start_done_) * (total - done)
          : -1.0;
  const std::string line =
      FitToWidth(ProgressLine(what_, unit_, done, total, seconds_left), output_.width);
  std::fprintf(output_.file, "\r%s\033[K", line.c_str());
  std::fflush(output_.file);
  shown_ = true;
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!shown_) return;
  std::fputs("\r\033[K", output_.file);
  std::fflush(output_.file);
  shown_ = false;
  last_print_s_ = -1.0;
}

}  // namespace tofguard::app
