#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/*_fuzz.cpp) with clang, ASan and UBSan in build-fuzz/
# and runs each for a bounded time (default 30 s, or the first argument) from its committed
# corpus (tests/fuzz/corpus/<target>/). New inputs go to build-fuzz/corpus/<target>/, crashes
# to build-fuzz/findings/<target>/; a fixed finding is copied into the committed corpus as
# finding-<what>, where tests/robot/fuzz_corpus_test.cpp replays it in the normal build.
# Prints the executions per target; exits non-zero if any target found a crash.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${TOFGUARD_FUZZ_DIR:-"$root/build-fuzz"}
seconds=${1:-30}
targets=(csv recording_yaml png_frame recording)

# -fbracket-depth: nodes/smoothing.cpp's median network is a fold over 319 operations, past
# clang's default nesting limit of 256 (gcc has none).
if [[ ! -f "$build/build.ninja" ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link -fbracket-depth=1024" -DTOFGUARD_SANITIZE=address,undefined \
    -DTOFGUARD_BUILD_TESTS=OFF -DTOFGUARD_BUILD_BENCH=OFF -DTOFGUARD_BUILD_FUZZ=ON >/dev/null
fi
ninja -C "$build" -j "${TOFGUARD_JOBS:-2}" "${targets[@]/#/fuzz_}" | { grep -v '^ninja: no work to do\.$' || true; }

export UBSAN_OPTIONS="suppressions=$root/tests/sanitizers/ubsan.supp:print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="detect_leaks=1"
status=0
for target in "${targets[@]}"; do
  mkdir -p "$build/corpus/$target" "$build/findings/$target"
  log="$build/fuzz_$target.log"
  # -max_len: a frame PNG is 2 to 8 kB; config and CSV text are small.
  max_len=8192
  [[ $target == png_frame ]] && max_len=16384
  if ! "$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/findings/$target/" \
      "$build/corpus/$target" "$root/tests/fuzz/corpus/$target" >"$log" 2>&1; then
    status=1
    echo "fuzz_$target: FINDING, see $log and $build/findings/$target/"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  corpus=$(ls "$build/corpus/$target" | wc -l)
  echo "fuzz_$target: ${execs:-?} executions in ${seconds} s, $corpus new corpus inputs"
done
exit $status
