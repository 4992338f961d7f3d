// A thread that calls `tick` every `period` until stopped: the run's status line, the soak's
// memory sampler. Stop() (or the destructor) wakes it at once and waits for a tick in progress;
// `tick` runs on that thread only, so its state needs no lock while the thread lives and may be
// read after Stop().
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace tofguard {

class Periodic {
 public:
  // With `tick_at_start`, the first tick is at once, else one period in.
  Periodic(std::chrono::milliseconds period, bool tick_at_start, std::function<void()> tick)
      : period_(period), tick_(std::move(tick)) {
    thread_ = std::thread([this, tick_at_start] { Loop(tick_at_start); });
  }
  ~Periodic() { Stop(); }
  Periodic(const Periodic&) = delete;
  Periodic& operator=(const Periodic&) = delete;

  void Stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }

 private:
  void Loop(bool tick_at_start) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (tick_at_start) tick_();
    while (!wake_.wait_for(lock, period_, [this] { return stop_; })) tick_();
  }

  const std::chrono::milliseconds period_;
  const std::function<void()> tick_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace tofguard
