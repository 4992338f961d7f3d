#include "hw/deadline_sensors.h"

#include <chrono>
#include <cmath>
#include <utility>

namespace tofguard::hw {

DeadlineCaller::DeadlineCaller(std::string device, double timeout_s)
    : device_(std::move(device)), timeout_s_(timeout_s) {
  if (!(timeout_s > 0.0 && timeout_s <= 3600.0)) {
    throw std::invalid_argument(device_ + ": acquire timeout must be in (0, 3600] s");
  }
}

DeadlineCaller::~DeadlineCaller() { Stop(); }

void DeadlineCaller::Start() {
  thread_ = std::thread([this] { Loop(); });
}

void DeadlineCaller::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_device_.notify_one();
  if (thread_.joinable()) thread_.join();
}

uint64_t DeadlineCaller::timeouts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return timeouts_;
}

uint64_t DeadlineCaller::refused_busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return refused_busy_;
}

bool DeadlineCaller::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_ == State::kAbandoned;
}

bool DeadlineCaller::WaitLocked(std::unique_lock<std::mutex>& lock) {
  const auto timeout = std::chrono::nanoseconds(std::llround(timeout_s_ * 1e9));
  if (!wake_caller_.wait_for(lock, timeout, [this] { return state_ == State::kDone; })) {
    // A call the device thread has not taken yet is withdrawn: nothing runs inside the device,
    // so the next call is passed on. Only a call running inside the device blocks later ones.
    state_ = state_ == State::kRequested ? State::kIdle : State::kAbandoned;
    ++timeouts_;
    throw std::runtime_error(device_ + ": Acquire did not return within " +
                             std::to_string(std::lround(timeout_s_ * 1e3)) + " ms");
  }
  state_ = State::kIdle;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  return result_;
}

void DeadlineCaller::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    lock.unlock();
    BeforeWaiting();
    lock.lock();
    wake_device_.wait(lock, [this] { return stop_ || state_ == State::kRequested; });
    if (state_ != State::kRequested) return;  // stop_ with no call pending
    state_ = State::kRunning;
    lock.unlock();
    bool result = false;
    std::exception_ptr error;
    try {
      result = Invoke();
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (state_ == State::kAbandoned) {
      state_ = State::kIdle;  // nobody waits: the late data is discarded
      continue;
    }
    result_ = result;
    error_ = error;
    state_ = State::kDone;
    wake_caller_.notify_one();
  }
}

DeadlineCamera::DeadlineCamera(TofCamera* device, double timeout_s)
    : DeadlineCaller("camera " + device->config().name, timeout_s), device_(device) {
  Start();
}

DeadlineCamera::~DeadlineCamera() { Stop(); }

bool DeadlineCamera::Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) {
  const bool ok = Call([&] {
    cycle_ = cycle;
    timing_ = timing;
  });
  if (ok) std::swap(*frame, buffer_);
  return ok;
}

bool DeadlineCamera::Invoke() { return device_->Acquire(cycle_, timing_, &buffer_); }

DeadlineLaser::DeadlineLaser(LaserScanner* device, double timeout_s)
    : DeadlineCaller("laser " + device->config().name, timeout_s), device_(device) {
  Start();
}

DeadlineLaser::~DeadlineLaser() { Stop(); }

bool DeadlineLaser::Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) {
  const bool ok = Call([&] {
    cycle_ = cycle;
    stamp_ns_ = stamp_ns;
  });
  if (ok) std::swap(*scan, buffer_);
  return ok;
}

bool DeadlineLaser::Invoke() { return device_->Acquire(cycle_, stamp_ns_, &buffer_); }

}  // namespace tofguard::hw
