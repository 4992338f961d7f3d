#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer on),
# in build-asan/. Slow to build (about 10 min on 2 cores); the last step of .ci/run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TOFGUARD_ASAN_DIR:-"$root/build-asan"}
"$root/scripts/setup.sh"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTOFGUARD_SANITIZE=address,undefined -DTOFGUARD_BUILD_BENCH=OFF >/dev/null
fi
ninja -C "$build" -j "${TOFGUARD_JOBS:-2}" --quiet | { grep -v '^ninja: no work to do\.$' || true; }
cd "$build"
export UBSAN_OPTIONS="suppressions=$root/tests/sanitizers/ubsan.supp:print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
# Skipped here: numeric sweeps that run code the unit and other evaluate tests run, and that
# under the sanitizers alone would take minutes: CatalogTest (the whole scene catalog),
# HiddenObstacleSceneTest (three scenes and a floor), AddedSceneTest.TheOutline... (three
# scenes twice), EvaluateTest's ramp drive, bright-pixel and minimum-height tests (a scene each
# at length), AddedSceneTest's ramp (two presets), and DriveTest's closed loop with and without
# memory (70 cycles, two cameras rebuilt each; ObstacleMemoryTest and DriveTest's laser-only run
# cover its code here).
ctest --output-on-failure -j 2 --timeout 900 \
  -E '^(CatalogTest|HiddenObstacleSceneTest|AddedSceneTest\.(TheOutline|AShallowRamp)|EvaluateTest\.(ADriveOntoTheRamp|BrightObstaclePixels|BothSidesOfTheMinimumObjectHeight)|DriveTest\.ABoxPassed)'
