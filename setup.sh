#!/usr/bin/env bash
# Set-up for a fresh Debian 12 machine: installs the Debian packages soro needs that are missing,
# then configures and builds soro in build/ (Release, Ninja). Safe to run again.
#   ./setup.sh          install + configure + build
#   ./setup.sh --test   the same, then the whole test suite (what CI runs, README command 2):
#                       1. the tests of build/ (ctest -LE long: all but the longest experiments);
#                       2. the checking build build-sanitize/ (clang, AddressSanitizer and
#                          UndefinedBehaviorSanitizer on every target, the libFuzzer targets) and
#                          its tests without the experiments, with short fuzzing runs of every
#                          reader (docs/robustness.md).
# Environment: SORO_BUILD_DIR (default build), SORO_BUILD_TYPE (default Release), SORO_JOBS (default
# nproc), SORO_SANITIZE_BUILD_DIR (default build-sanitize).
set -euo pipefail
cd "$(dirname "$0")"
mode=build
case "${1:-}" in
  "") ;;
  --test) mode=test ;;
  *) echo "usage: ./setup.sh [--test]" >&2; exit 2 ;;
esac

packages=(
  build-essential cmake ninja-build pkg-config git
  libsimbody-dev libeigen3-dev libsuitesparse-dev libopenblas-dev
  libassimp-dev libpugixml-dev zlib1g-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-matplotlib
  libqhull-dev openmpi-bin libopenmpi-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  clang libclang-rt-14-dev llvm
  libjs-three chromium python3-pil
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

[ "$mode" = test ] || exit 0

jobs=${SORO_JOBS:-$(nproc)}
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" -LE long

# The checking build: -O2 (Eigen's small fixed-size products are not inlined at -O1, which makes
# the FEM tests 100x slower), line tables for readable reports; benchmarks are not built.
check_dir=${SORO_SANITIZE_BUILD_DIR:-build-sanitize}
CC=clang CXX=clang++ cmake -S . -B "$check_dir" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  "-DCMAKE_CXX_FLAGS_DEBUG=-O2 -gline-tables-only" "-DCMAKE_C_FLAGS_DEBUG=-O2 -gline-tables-only" \
  -DSORO_SANITIZE=address,undefined -DSORO_BUILD_FUZZERS=ON -DSORO_BUILD_BENCHMARKS=OFF
cmake --build "$check_dir" -j "$jobs"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$check_dir" --output-on-failure -j "$jobs" -LE experiment
