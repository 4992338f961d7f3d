#!/usr/bin/env bash
# The main job: the simulated robot in the embedded default scene, headless, 100 cycles at the
# robot's 10 Hz, ending in the summary. Extra arguments go to `tofguard run`.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh"
exec "${TOFGUARD_BUILD_DIR:-"$root/build"}/tofguard" run --realtime --cycles 100 "$@"
