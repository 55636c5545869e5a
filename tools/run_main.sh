#!/usr/bin/env bash
# The main job: set up, build, and reproduce the paper at the size of this machine:
# `grainflow reproduce --grid quick` runs sweeps/quick.json (18 (I, K) points, about 4 minutes
# on 2 cores) into results/quick.json, fits the laws (results/quick-fit.json, and the table in
# results/quick/fit-table.txt) and draws the figures (results/quick/figures/). Interrupted, it
# resumes: completed points are skipped. The full grid: add --grid paper (days on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
build/grainflow reproduce "$@"
