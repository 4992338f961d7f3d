// SIGINT and SIGTERM as a clean stop of `tofguard run`: while a StopOnSignal lives, the first
// of them calls Engine::RequestStop(), so the run ends after the cycles in flight and the job
// finishes normally (recording closed at its last whole cycle, summary printed). The handler is
// installed with SA_RESETHAND: a second signal ends the process as usual. Only one instance at a
// time (a signal handler has only globals to reach the engine by); not thread-safe.
#pragma once

#include "engine/engine.h"

namespace tofguard::app {

class StopOnSignal {
 public:
  // Without an engine the handler only notes the signal: installed before a slow start-up (the
  // floor calibration), so that a signal then ends the job with its summary too. Attach() hands
  // it the engine, stopped at once if the signal came already; Attach(nullptr) before the engine
  // goes.
  explicit StopOnSignal(engine::Engine* engine = nullptr);
  void Attach(engine::Engine* engine);
  ~StopOnSignal();  // restores the previous handlers
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  // The signal that stopped the run (SIGINT, SIGTERM), or 0.
  int signal() const;
};

// "SIGINT", "SIGTERM", else "signal N".
const char* StopSignalName(int signal);

}  // namespace tofguard::app
