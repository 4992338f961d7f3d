#!/usr/bin/env bash
# The chaos soak of docs/safety.md: builds tofguard (scripts/build.sh), then 2 minutes of the
# real-time engine on the simulated robot under seeded sensor faults; exits non-zero when any
# check fails. The figures go to build/soak.json; the run is recorded into build/soak-recording/
# (about 40 MB), and every cycle must be on disk or counted.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TOFGUARD_BUILD_DIR:-"$root/build"}
"$root/scripts/build.sh"
rm -rf "$build/soak-recording"
"$build/tofguard" soak --seconds "${TOFGUARD_SOAK_SECONDS:-120}" --seed "${TOFGUARD_SOAK_SEED:-1}" \
  --json "$build/soak.json" --record "$build/soak-recording"
