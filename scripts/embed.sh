#!/usr/bin/env bash
# The library as another project uses it: installs the build of scripts/test.sh into
# build/install, builds examples/embed against that tree with find_package(tofguard) and runs it.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TOFGUARD_BUILD_DIR:-"$root/build"}
prefix="$build/install"
rm -rf "$prefix" "$build/embed"
cmake --install "$build" --prefix "$prefix" >/dev/null
# Only the installed tree: the example must not see the source folders.
cmake -S "$root/examples/embed" -B "$build/embed" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
ninja -C "$build/embed" --quiet
"$build/embed/embed" >"$build/embed/embed.log"
tail -n 1 "$build/embed/embed.log"
echo "embed: examples/embed built against $prefix and ran"
