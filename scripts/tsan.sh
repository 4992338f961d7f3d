#!/usr/bin/env bash
# The graph tests under ThreadSanitizer, in build-tsan/: every test binary that runs the flow
# graph or a thread of its own (tests_engine, tests_robot, tests_app, tests_monitor), then a canary with a deliberate
# race between the two camera chains, which TSan must report (docs/safety.md). Exits non-zero
# on any report in the tests, or if the canary's race goes unreported. Not part of CI yet.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TOFGUARD_TSAN_DIR:-"$root/build-tsan"}
"$root/scripts/setup.sh"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTOFGUARD_SANITIZE=thread -DTOFGUARD_BUILD_BENCH=OFF >/dev/null
fi
ninja -C "$build" -j "${TOFGUARD_JOBS:-2}" --quiet tests_engine tests_robot tests_app tests_monitor \
  tsan_canary |
  { grep -v '^ninja: no work to do\.$' || true; }
cd "$build"
export TSAN_OPTIONS="suppressions=$root/tests/sanitizers/tsan.supp:halt_on_error=1:second_deadlock_stack=1"
ctest --output-on-failure -j 2 --timeout 900 -L "^(engine|robot|app|monitor)$"

# The canary must stop at its race, in its racy camera, and at nothing before it.
canary_log="$build/tsan_canary.log"
if "$build/tsan_canary" >"$canary_log" 2>&1; then
  cat "$canary_log"
  echo "tsan.sh: the canary's race went unreported: the annotations hide races" >&2
  exit 1
fi
if ! grep -A 2 'WARNING: ThreadSanitizer: data race' "$canary_log" |
  grep -q '#0 .*Acquire .*tests/sanitizers/tsan_canary.cpp'; then
  cat "$canary_log"
  echo "tsan.sh: the canary failed, but not with its own race" >&2
  exit 1
fi
echo "tsan.sh: the canary's race was reported, as it must be"
