#!/usr/bin/env bash
# Issue 21's model study (docs/reproduction.md): every model variant of sweeps/reproduction/
# at its three state points, into results/reproduction/<variant>.gfdb (resumable: a database's
# completed records are kept), then the table of the paper's laws under each variant and of
# the readings the text leaves open, results/reproduction/table.md. About two hours of both
# cores on a 2-core machine.
#   tools/reproduction.sh [variant ...]   (default: all; standard first, the baseline)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_TARGET=grainflow tools/setup.sh
mkdir -p results/reproduction
variants=("$@")
# (the size study at I = 0.001, size-*-I0p001, is the costly part: 11 + 33 minutes of both cores, measured)
[ ${#variants[@]} -eq 0 ] && variants=(standard sphere area single-damping unclipped tangential-damping kt-2-7 kt-1 rolling area-unclipped size-10000 size-40000 size-2000-I0p001 size-40000-I0p001)
for v in "${variants[@]}"; do
  build/grainflow sweep "sweeps/reproduction/$v.json" --db "$(tools/gfdb_path.sh "results/reproduction/$v" --writable)" \
    --checkpoint-dir "results/reproduction/checkpoints" --threads "$(nproc)"
done
dbs=()
for v in standard sphere area single-damping unclipped tangential-damping kt-2-7 kt-1 rolling area-unclipped size-10000 size-40000; do
  db=$(tools/gfdb_path.sh "results/reproduction/$v")
  [ -e "$db" ] && dbs+=("$db")
done
/usr/bin/python3 tools/reproduction_table.py "${dbs[@]}" >results/reproduction/table.md
# the size study: every standard-model point against N, with the paper grid's (0.001, 1e-3) as
# its 10^4-grain member at I = 0.001 (once that point is in results/paper.gfdb)
sizes=()
for v in standard size-10000 size-40000 size-2000-I0p001 size-40000-I0p001; do
  db=$(tools/gfdb_path.sh "results/reproduction/$v")
  [ -e "$db" ] && sizes+=("$db")
done
[ -e results/paper.gfdb ] && sizes+=(results/paper.gfdb)
/usr/bin/python3 tools/size_table.py "${sizes[@]}" >results/reproduction/size-table.md
# issue 33's size study (K = 1e-3, I = 0.001-0.1, N = 10^4 and up: results/size-study/README.md)
study=(results/size-study/*.gfdb)
[ -e "${study[0]}" ] && { echo; /usr/bin/python3 tools/size_study_summary.py "${study[@]}"; } >>results/reproduction/size-table.md
# the cell's standing shear waves in each record's psi (docs/model.md section 16)
[ -e "${study[0]}" ] && { echo; echo "## The cell's standing shear waves in psi (tools/ringing_table.py)"; echo
  /usr/bin/python3 tools/ringing_table.py "${study[@]}"; } >>results/reproduction/size-table.md
echo "reproduction: results/reproduction/table.md and size-table.md" >&2
# the paper's laws against the standard model on the paper grid (committed, complete) and
# against the variants closest to the paper (docs/reproduction.md)
/usr/bin/python3 tools/reproduction_figures.py results/paper.gfdb results/reproduction \
  results/reproduction/figures standard area area-unclipped
