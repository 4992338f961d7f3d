// Sensors behind a deadline: a device driver whose Acquire never returns (a hung USB or Ethernet
// camera, a stuck laser) must not stall the engine's join (docs/safety.md). These decorators run
// the device's Acquire on a thread of their own and give up on it after `timeout_s`: the call
// then throws, so the engine counts the input as missing and reports its view blocked, while the
// other sources' cycles go on. While the device is still inside the call it gave up on, every
// further Acquire throws at once (no second call is stacked on a hung driver); when the device
// returns, its late data is discarded and the next Acquire is passed on again.
//
// The device writes into the decorator's own buffers and a completed call swaps them with the
// caller's, so the caller never shares memory with a call it abandoned, and nothing is
// allocated once both buffers are sized. Destroying a decorator waits for a call still running
// inside its device.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "hw/sensors.h"

namespace tofguard::hw {

// The thread and hand-off shared by the decorators.
class DeadlineCaller {
 public:
  DeadlineCaller(const DeadlineCaller&) = delete;
  DeadlineCaller& operator=(const DeadlineCaller&) = delete;

  double timeout_s() const { return timeout_s_; }
  // Calls given up on after the timeout, and calls refused because the device was still inside
  // one of those.
  uint64_t timeouts() const;
  uint64_t refused_busy() const;
  // Still inside a call it gave up on.
  bool busy() const;

 protected:
  DeadlineCaller(std::string device, double timeout_s);
  ~DeadlineCaller();
  // Starts the device thread; the derived class's constructor calls it last.
  void Start();
  // Ends the device thread (waiting for a call still inside the device); the derived class's
  // destructor calls it first, while Invoke() can still run.
  void Stop();

  // Runs prepare() (copy the call's arguments) and then Invoke() on the device thread, and
  // returns Invoke()'s result if it finished within the timeout. Throws std::runtime_error if it
  // did not, or if the device is still inside an earlier call; rethrows what Invoke() threw.
  template <typename Prepare>
  bool Call(Prepare&& prepare) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (state_ == State::kAbandoned) {
      ++refused_busy_;
      throw std::runtime_error(device_ + ": still inside an Acquire that did not return in time");
    }
    prepare();
    state_ = State::kRequested;
    wake_device_.notify_one();
    return WaitLocked(lock);
  }
  // The device's call, run on the device thread.
  virtual bool Invoke() = 0;
  // Runs on the device thread before each wait for a call, with no lock held: a thread the
  // scheduler starves is here while calls arrive (tests hold it here).
  virtual void BeforeWaiting() {}

 private:
  enum class State {
    kIdle,       // no call
    kRequested,  // a caller waits; the device thread has not taken the call yet
    kRunning,    // a caller waits; Invoke() is running
    kDone,       // Invoke() returned to a waiting caller
    kAbandoned,  // the caller gave up; Invoke() is still running
  };
  bool WaitLocked(std::unique_lock<std::mutex>& lock);
  void Loop();

  const std::string device_;
  const double timeout_s_;
  mutable std::mutex mutex_;
  std::condition_variable wake_device_;
  std::condition_variable wake_caller_;
  State state_ = State::kIdle;
  bool stop_ = false;
  bool result_ = false;
  std::exception_ptr error_;
  uint64_t timeouts_ = 0;
  uint64_t refused_busy_ = 0;
  std::thread thread_;
};

// A camera whose Acquire gives up after timeout_s. Configuration calls go to the device
// directly (they are made before the run, not while an Acquire may be running).
class DeadlineCamera final : public TofCamera, public DeadlineCaller {
 public:
  DeadlineCamera(TofCamera* device, double timeout_s);
  ~DeadlineCamera() override;
  const CameraConfig& config() const override { return device_->config(); }
  void SetIntegrationTime(double seconds) override { device_->SetIntegrationTime(seconds); }
  void SetFrameRate(double hz) override { device_->SetFrameRate(hz); }
  void SetTriggerMode(TriggerMode mode) override { device_->SetTriggerMode(mode); }
  bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) override;

 private:
  bool Invoke() override;
  TofCamera* device_;
  uint64_t cycle_ = 0;
  ExposureTiming timing_;
  TofFrame buffer_;
};

class DeadlineLaser final : public LaserScanner, public DeadlineCaller {
 public:
  DeadlineLaser(LaserScanner* device, double timeout_s);
  ~DeadlineLaser() override;
  const LaserConfig& config() const override { return device_->config(); }
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override;

 private:
  bool Invoke() override;
  LaserScanner* device_;
  uint64_t cycle_ = 0;
  int64_t stamp_ns_ = 0;
  LaserScan buffer_;
};

}  // namespace tofguard::hw
