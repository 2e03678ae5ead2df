#!/usr/bin/env bash
# Set-up for a fresh Debian 12 machine: installs the Debian packages soro needs that are missing,
# then configures and builds soro in build/ (Release, Ninja). Safe to run again.
#   ./setup.sh            install + configure + build
# Environment: SORO_BUILD_DIR (default build), SORO_BUILD_TYPE (default Release), SORO_JOBS (default nproc).
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake ninja-build pkg-config git
  libsimbody-dev libeigen3-dev libsuitesparse-dev libopenblas-dev
  libassimp-dev libpugixml-dev zlib1g-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-matplotlib
  libqhull-dev openmpi-bin libopenmpi-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir=${SORO_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${SORO_BUILD_TYPE:-Release}"
cmake --build "$build_dir" -j "${SORO_JOBS:-$(nproc)}"
