#!/usr/bin/env bash
# The headless robot build (issue 19): configures with -DTOFGUARD_MONITOR=OFF into
# build-headless/, builds tofguard and the CLI's tests (the one layer the monitor switch
# changes; the layers below never see it, and scripts/test.sh builds their tests), and checks
# that neither the configuration nor the binary touches the GUI libraries: none in
# CMakeCache.txt, none among the binary's own needed libraries, no ImGui, GLFW, EGL or OpenGL
# in its ldd. Then a short run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TOFGUARD_HEADLESS_DIR:-"$root/build-headless"}
"$root/scripts/setup.sh"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTOFGUARD_MONITOR=OFF \
    -DTOFGUARD_BUILD_BENCH=OFF >/dev/null
fi
ninja -C "$build" -j "${TOFGUARD_JOBS:-2}" --quiet tofguard tests_app |
  { grep -v '^ninja: no work to do\.$' || true; }
# Direct: nothing of the GUI. Transitive (ldd): no ImGui, GLFW, EGL or OpenGL; Debian's
# libopencv_core itself needs libGLX and so libX11 (OpenCV is built with OpenGL support), which
# no OpenCV user avoids.
gui_direct='imgui|glfw|EGL|OpenGL|GLX|libGL\.|X11|xcb'
gui_any='imgui|glfw|libEGL|libOpenGL'
if grep -iE '^[^#/]*(imgui|glfw|OpenGL|EGL)[^=]*=' "$build/CMakeCache.txt" | grep -v '=.*-NOTFOUND$' |
   grep -viE '^TOFGUARD_MONITOR' >/dev/null; then
  echo "headless: the configuration looked for a GUI library:" >&2
  grep -iE '^[^#/]*(imgui|glfw|OpenGL|EGL)[^=]*=' "$build/CMakeCache.txt" >&2
  exit 1
fi
if readelf -d "$build/tofguard" | grep NEEDED | grep -E "$gui_direct" >&2 ||
   ldd "$build/tofguard" | grep -E "$gui_any" >&2; then
  echo "headless: build-headless/tofguard links the GUI libraries above" >&2
  exit 1
fi
"$build/tofguard" run --cycles 5 >/dev/null
if "$build/tofguard" --help | grep -qE '^ +(monitor|snapshot) '; then
  echo "headless: build-headless/tofguard still has the monitor verb" >&2
  exit 1
fi
echo "headless: tofguard and the CLI tests built without the GUI libraries"
