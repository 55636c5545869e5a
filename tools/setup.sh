#!/usr/bin/env bash
# Install what grainflow needs from Debian's packages (only what is missing), then build it.
#   tools/setup.sh                 # release build in build/
#   BUILD_DIR=b CMAKE_ARGS="-DGRAINFLOW_WERROR=ON" tools/setup.sh
#   BUILD_TARGET=grainflow tools/setup.sh   # only the command line (not the tests or benchmarks)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}

packages=(cmake make g++ git libeigen3-dev nlohmann-json3-dev zlib1g-dev libcli11-dev libgtest-dev libbenchmark-dev python3 python3-matplotlib python3-scipy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-} >/dev/null
# shellcheck disable=SC2086
cmake --build "$build_dir" -j "$(nproc)" ${BUILD_TARGET:+--target $BUILD_TARGET}
echo "setup: built ${BUILD_TARGET:-everything} in $build_dir" >&2
