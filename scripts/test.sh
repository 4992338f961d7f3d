#!/usr/bin/env bash
# The whole test suite: the layering check (scripts/check_layers.sh), the build (as
# scripts/build.sh), then every GoogleTest through ctest.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TOFGUARD_BUILD_DIR:-"$root/build"}
"$root/scripts/check_layers.sh"
"$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure -j 2 --timeout 300
