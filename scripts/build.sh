#!/usr/bin/env bash
# Installs what is missing, configures once and builds tofguard in Release into build/.
# A second run reinstalls nothing and rebuilds nothing that is up to date.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TOFGUARD_BUILD_DIR:-"$root/build"}

"$root/scripts/setup.sh"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
# Two cores: keep the build within memory and the machine responsive.
ninja -C "$build" -j "${TOFGUARD_JOBS:-2}" --quiet | { grep -v '^ninja: no work to do\.$' || true; }
test -x "$build/tofguard"
