#!/usr/bin/env bash
# Are the error bars right? Runs the calibration sweeps (sweeps/calibration/*.json: 8 or more
# seeds at each setting) into results/calibration/, then prints, per observable, the scatter of
# the seeds over the mean reported standard error, with that ratio's own uncertainty, the drift
# test's false alarms, the coverage of the fit's 95% intervals, the bar of issue 34 and db
# compare's false alarms (docs/error-bars.md). Interrupted, it resumes: finished runs are kept.
# About 40 minutes on 2 cores for the first seven, 2.5 hours more for the run command's
# defaults (run-defaults-*: 48 seeds at N = 1000, 16-32 at 10^4; docs/error-bars.md section 8).
#   tools/error_calibration.sh [--threads N]
set -euo pipefail
cd "$(dirname "$0")/.."
threads=2
[ "${1:-}" = "--threads" ] && threads=$2
[ -x build/grainflow ] || tools/setup.sh
mkdir -p results/calibration
for spec in n1000 n1000-lowI n10000 coverage n10000-lowI sizes-quantiles sizes-independent \
  run-defaults-s4 run-defaults-s8 run-defaults-s15 run-defaults-s40; do
  build/grainflow sweep "sweeps/calibration/$spec.json" --threads "$threads" --db "$(tools/gfdb_path.sh "results/calibration/$spec" --writable)"
done
/usr/bin/python3 tools/error_calibration.py results/calibration --grainflow build/grainflow \
  --markdown results/calibration/table.md
# the candidates of issue 34 on the long runs at the run command's defaults (docs/error-bars.md section 8)
/usr/bin/python3 tools/error_cause.py results/calibration/run-defaults-s40.gfdb --fixed-cut 3 --truncate 4,8,15 \
  --markdown results/calibration/cause.md
/usr/bin/python3 tools/error_cause.py results/calibration/run-defaults-s15.gfdb --fixed-cut 3 --truncate 8 \
  --markdown results/calibration/cause-s15.md
