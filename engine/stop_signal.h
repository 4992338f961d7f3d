// SIGINT and SIGTERM as a clean stop of `tofguard run`: while a StopOnSignal lives, the first
// of them calls Engine::RequestStop(), so the run ends after the cycles in flight and the job
// finishes normally (recording closed at its last whole cycle, summary printed). The handler is
// installed with SA_RESETHAND: a second signal ends the process as usual. Only one instance at a
// time (a signal handler has only globals to reach the engine by); not thread-safe.
#pragma once

#include "engine/engine.h"

namespace tofguard::engine {

class StopOnSignal {
 public:
  explicit StopOnSignal(Engine* engine);
  ~StopOnSignal();  // restores the previous handlers
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  // The signal that stopped the run (SIGINT, SIGTERM), or 0.
  int signal() const;
};

// "SIGINT", "SIGTERM", else "signal N".
const char* StopSignalName(int signal);

}  // namespace tofguard::engine
