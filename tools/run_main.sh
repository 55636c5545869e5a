#!/usr/bin/env bash
# The main job: set up, build, and run the paper's reproduction sized for this machine, the
# quick sweep (sweeps/quick.json: 18 (I, K) points, about 20 minutes on 2 cores), into
# results/quick.json. Interrupted, it resumes: completed points are skipped.
# The full-fidelity grid: build/grainflow sweep sweeps/paper.json (days on 2 cores).
# Extra arguments go to `grainflow sweep` (see `build/grainflow sweep --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
mkdir -p results
build/grainflow sweep sweeps/quick.json "$@"
build/grainflow db list results/quick.json
build/grainflow db export-csv results/quick.json --out results/quick.csv
echo "results: results/quick.json (records), results/quick.csv (observables)" >&2
