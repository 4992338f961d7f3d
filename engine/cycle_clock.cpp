#include "engine/cycle_clock.h"

#include <algorithm>

namespace tofguard::engine {

CycleClock::CycleClock(const hw::TriggerChain* chain, bool realtime, int pending_depth,
                       uint64_t first_cycle)
    : chain_(chain),
      realtime_(realtime),
      depth_(std::max(1, pending_depth)),  // the engine refuses < 1 before it runs
      pending_(depth_),
      next_cycle_(first_cycle) {}

void CycleClock::BeginRun(uint64_t count, int64_t now_ns) {
  run_start_wall_ns_ = now_ns - chain_->Timing(next_cycle_).start_ns;
  end_ = next_cycle_ + count;
}

CycleClock::Pending CycleClock::PopOldest() {
  const Pending oldest = At(0);
  head_ = (head_ + 1) % depth_;
  --size_;
  return oldest;
}

ClockAction CycleClock::Next(int64_t now_ns, bool token_free, bool stop) {
  if (stop) end_ = std::min(end_, next_cycle_);
  while (true) {
    if (size_ > 0 && token_free) {
      const Pending waiting = PopOldest();
      return {ClockAction::kPost, waiting.cycle, waiting.due_wall_ns, waiting.cycle + 1 == end_};
    }
    if (next_cycle_ >= end_) {
      return {size_ > 0 ? ClockAction::kWaitForToken : ClockAction::kDone};
    }
    int64_t due_wall_ns = now_ns;
    bool dropped = false;
    if (realtime_) {
      due_wall_ns = run_start_wall_ns_ + chain_->Timing(next_cycle_).complete_ns();
      if (now_ns < due_wall_ns) {
        ClockAction wait{ClockAction::kWaitUntil};
        wait.until_ns = due_wall_ns;
        return wait;
      }
      if (size_ == depth_) {
        PopOldest();
        dropped = true;
      }
    } else if (size_ == depth_) {
      return {ClockAction::kWaitForToken};  // fast mode: back-pressure, never drop
    }
    At(size_) = {next_cycle_, due_wall_ns};
    ++size_;
    ++next_cycle_;
    if (dropped) return {ClockAction::kDropped};
  }
}

}  // namespace tofguard::engine
