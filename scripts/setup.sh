#!/usr/bin/env bash
# Installs the Debian 12 packages tofguard needs, and only those missing.
# Idempotent: a second run installs nothing and touches nothing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libtbb-dev libeigen3-dev libopencv-dev
  libimgui-dev libstb-dev libglfw3-dev libegl-dev libgl-dev libopengl-dev libegl-mesa0
  libgl1-mesa-dri fonts-dejavu-core libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  xvfb xauth
  cyclonedds-dev cyclonedds-tools libfastrtps-dev libfastcdr-dev iproute2
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
