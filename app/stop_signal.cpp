#include "app/stop_signal.h"

#include <csignal>

#include "core/yaml_reader.h"

namespace tofguard::app {

namespace {

// What the handler reaches. Lock-free atomics only: they are safe in a signal handler.
std::atomic<engine::Engine*> g_engine{nullptr};
std::atomic<int> g_signal{0};
std::atomic<bool> active_{false};  // one StopOnSignal at a time
struct sigaction g_previous[2];
constexpr int kSignals[2] = {SIGINT, SIGTERM};

void OnSignal(int signal) {
  g_signal.store(signal, std::memory_order_relaxed);
  if (engine::Engine* engine = g_engine.load(std::memory_order_relaxed)) engine->RequestStop();
}

}  // namespace

StopOnSignal::StopOnSignal(engine::Engine* engine) {
  static_assert(std::atomic<engine::Engine*>::is_always_lock_free &&
                std::atomic<bool>::is_always_lock_free);
  if (active_.exchange(true))
    throw ConfigError("internal: a second StopOnSignal while one is active");
  g_signal.store(0);
  g_engine.store(engine);
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  for (int i = 0; i < 2; ++i) sigaction(kSignals[i], &action, &g_previous[i]);
}

StopOnSignal::~StopOnSignal() {
  for (int i = 0; i < 2; ++i) sigaction(kSignals[i], &g_previous[i], nullptr);
  g_engine.store(nullptr);
  active_.store(false);
}

void StopOnSignal::Attach(engine::Engine* engine) {
  g_engine.store(engine);
  // A signal between the store and here has stopped it already; one before it is seen here.
  if (engine != nullptr && g_signal.load() != 0) engine->RequestStop();
}

int StopOnSignal::signal() const { return g_signal.load(); }

const char* StopSignalName(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

}  // namespace tofguard::app
