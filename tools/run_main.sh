#!/usr/bin/env bash
# The main job: set up, build, and run the default state point of the paper
# (N = 10^4 disks, I = 0.1, K = 1e-3, 15 strain units as the paper samples, all cores).
# Extra arguments go to `grainflow run` (see `build/grainflow run --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
mkdir -p results
build/grainflow run --out results/default-run.json "$@"
