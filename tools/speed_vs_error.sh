#!/usr/bin/env bash
# Speed against error (docs/speed-vs-error.md): each shortcut of a run against a high-fidelity
# reference at the same state point, measured as one sweep per setting into one database.
# Two sets of settings:
#  levers (the default; DB results/speed_vs_error.gfdb), about 45 minutes on 2 cores:
#   (I, K) = (0.1, 1e-3): reference n_c = 100, N = 2000, 20 strain units, 4 seeds; then
#     n_c in {10, 20, 50, 200}, N in {500, 1000, 5000, 10^4}, strain in {5, 10}, skin in {0.1, 0.4}
#     (one lever at a time)
#   (I, K) = (0.01, 1e-3): reference n_c = 100, N = 2000, 10 strain units, 2 seeds; n_c in
#     {10, 20, 50}, N = 1000, strain 5, and N = 10^4 over 5 strain units
#   (I, K) = (0.1, 1e-5): reference n_c = 100, N = 1000, 10 strain units, 6 seeds; n_c in {10, 20, 50}
#   (I, K) = (1e-3, 1e-3): reference n_c = 100, N = 1000, 5 strain units, 2 seeds; n_c = 20
#  time-step (DB results/time_step_bias.gfdb), about 31 minutes on 2 cores: the time step as the
#  paper grid's lever (issue 16: n_c = 10 would halve its 11.8 hours) at the grid's low-I end,
#  where the levers set has two seeds (dv 2.6% off at n_c = 10, z = 1.7, unresolved):
#   (I, K) = (0.01, 1e-3): N = 2000, 10 strain units, n_c in {100, 20, 10}, seeds 1-8
#   (I, K) = (1e-3, 1e-3): N = 1000, 5 strain units, n_c in {100, 10}, seeds 1-4
# Then tools/speed_vs_error.py draws the table and the Pareto plot. A rerun runs only what the
# database lacks.
# Usage: tools/speed_vs_error.sh [levers|time-step] [DB]
set -euo pipefail
cd "$(dirname "$0")/.."
set_name=${1:-levers}
[ -x build/grainflow ] || tools/setup.sh
case $set_name in
  levers) db=${2:-$(tools/gfdb_path.sh results/speed_vs_error --writable)} ;;
  time-step) db=${2:-$(tools/gfdb_path.sh results/time_step_bias --writable)} ;;
  *) echo "usage: tools/speed_vs_error.sh [levers|time-step] [DB]" >&2; exit 2 ;;
esac
specs=$(mktemp -d)
trap 'rm -rf "$specs"' EXIT
n=0
setting() {  # I K N strain nc skin seeds (compression: the preparation its committed records were made by)
  n=$((n + 1))
  cat >"$specs/s$n.json" <<J
{"name": "speed_vs_error", "grid": {"I": [$1], "K": [$2]},
 "run": {"N": $3, "strain": $4, "nc": $5, "skin": $6, "seeds": [$7], "preparation": "compression"}}
J
  build/grainflow sweep "$specs/s$n.json" --threads 2 --db "$db" 2>&1 | tail -1
}
if [ "$set_name" = time-step ]; then
  s8="1, 2, 3, 4, 5, 6, 7, 8"
  for nc in 100 20 10; do setting 0.01 1e-3 2000 10 "$nc" 0.2 "$s8"; done
  for nc in 100 10; do setting 0.001 1e-3 1000 5 "$nc" 0.2 "1, 2, 3, 4"; done
  /usr/bin/python3 tools/speed_vs_error.py "$db" "${db%.*}"
  exit 0
fi
s4="1, 2, 3, 4"
setting 0.1 1e-3 2000 20 100 0.2 "$s4"  # reference
for nc in 10 20 50 200; do setting 0.1 1e-3 2000 20 "$nc" 0.2 "$s4"; done
for nn in 500 1000 5000 10000; do setting 0.1 1e-3 "$nn" 20 50 0.2 "$s4"; done
for st in 5 10; do setting 0.1 1e-3 2000 "$st" 50 0.2 "$s4"; done
for sk in 0.1 0.4; do setting 0.1 1e-3 2000 20 50 "$sk" "$s4"; done
setting 0.01 1e-3 2000 10 100 0.2 "1, 2"  # reference
for nc in 10 20 50; do setting 0.01 1e-3 2000 10 "$nc" 0.2 "1, 2"; done
setting 0.01 1e-3 1000 10 50 0.2 "1, 2"
setting 0.01 1e-3 10000 5 50 0.2 "1, 2"  # is the N = 2000 reference itself converged in N?
setting 0.01 1e-3 2000 5 50 0.2 "1, 2"
s6="1, 2, 3, 4, 5, 6"  # six seeds at K = 1e-5: two left n_c = 20 undecided (docs/speed-vs-error.md)
setting 0.1 1e-5 1000 10 100 0.2 "$s6"  # reference
for nc in 10 20 50; do setting 0.1 1e-5 1000 10 "$nc" 0.2 "$s6"; done
setting 0.001 1e-3 1000 5 100 0.2 "1, 2"  # reference at the grid's lowest I (N = 1000: 1.2e10 particle-steps a run)
setting 0.001 1e-3 1000 5 20 0.2 "1, 2"  # the grids' n_c there
/usr/bin/python3 tools/speed_vs_error.py "$db"
