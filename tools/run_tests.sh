#!/usr/bin/env bash
# Set up, build warning-free (-Werror), and run the whole test suite through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build} CMAKE_ARGS="-DGRAINFLOW_WERROR=ON ${CMAKE_ARGS:-}" tools/setup.sh
# tests run one at a time: each already uses both cores, and OpenMP threads that spin on an
# oversubscribed machine make every test slower
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure
