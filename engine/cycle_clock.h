// When each cycle enters the graph: the engine's clock thread asks Next() what to do and does
// it (engine/engine.cpp), so that the pacing, the pending queue and the overload policy are
// decided here, without threads, and tested alone (tests/engine/cycle_clock_test.cpp).
//
// Fast mode: cycles follow each other as fast as tokens come back, on the simulated clock, and
// are never dropped. Real time: a cycle becomes available when the trigger chain's timing says
// its last sensor is ready on the wall clock; it waits for a token in a ring of pending_depth,
// and when the ring is full the oldest waiting cycle gives way to the newest (dropped, counted).
#pragma once

#include <cstdint>
#include <vector>

#include "hw/trigger_chain.h"

namespace tofguard::engine {

struct ClockAction {
  enum Kind {
    kPost,          // a token is free: hand `cycle` to the graph
    kWaitUntil,     // nothing to do before wall time `until_ns` (or a token coming back)
    kWaitForToken,  // cycles wait and no token is free
    kDropped,       // the oldest waiting cycle was dropped for a newer one (count it)
    kDone,          // the run's cycles are all posted
  };
  Kind kind = kDone;
  uint64_t cycle = 0;
  int64_t due_wall_ns = 0;   // kPost: when the cycle's data was complete
  bool last_of_run = false;  // kPost: the run's last cycle
  int64_t until_ns = 0;      // kWaitUntil
};

class CycleClock {
 public:
  // The first run starts at cycle `first_cycle`.
  CycleClock(const hw::TriggerChain* chain, bool realtime, int pending_depth,
             uint64_t first_cycle = 0);

  // Starts a run of the next `count` cycles; in real time, the chain's cycle next_cycle()
  // starts at wall time `now_ns`.
  void BeginRun(uint64_t count, int64_t now_ns);
  // What to do at wall time `now_ns`, given whether a token is free. `stop`: no further cycle
  // becomes available; those waiting are still posted.
  ClockAction Next(int64_t now_ns, bool token_free, bool stop);

  uint64_t next_cycle() const { return next_cycle_; }

 private:
  struct Pending {
    uint64_t cycle = 0;
    int64_t due_wall_ns = 0;
  };
  Pending& At(int k) { return pending_[(head_ + k) % depth_]; }
  Pending PopOldest();

  const hw::TriggerChain* chain_;
  bool realtime_;
  int depth_;
  std::vector<Pending> pending_;  // ring of depth_, sized once: overload never grows memory
  int head_ = 0;
  int size_ = 0;
  uint64_t next_cycle_ = 0;
  uint64_t end_ = 0;
  int64_t run_start_wall_ns_ = 0;  // wall time of the chain's time 0
};

}  // namespace tofguard::engine
