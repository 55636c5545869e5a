#!/usr/bin/env bash
# The records a refactoring must leave unchanged, written by one build into OUTDIR: the smoke
# grid (a sweep database), three points of the quick grid at its settings (N = 1000, n_c = 20,
# 15 strain units), a --target-error run and a --replicas run. Compare two such sets with
#   tools/record_set.sh OLD_BIN old/ && tools/record_set.sh build/grainflow new/ && tools/record_set.sh --diff old/ new/
# (--diff-new-fields: keys that only the new set has, a measurement added, are not differences)
# (tools/record_diff.py: every field bitwise, apart from wall times, dates and the commit). About 2 minutes on 2 cores.
# A binary from before FIRE became the default preparation (2026-12-24) against one after it
# differs in every record (the smoke grid and `run` follow the default).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "$1" = "--diff" ] || [ "$1" = "--diff-new-fields" ]; then
  status=0
  opt=()
  [ "$1" = "--diff-new-fields" ] && opt=(--new-fields)  # a measurement added: its keys are not differences
  db_in() { if [ -d "$1/smoke.gfdb" ]; then echo "$1/smoke.gfdb"; else echo "$1/smoke.json"; fi; }
  python3 "$here/tools/record_diff.py" "${opt[@]}" --db "$(db_in "$2")" "$(db_in "$3")" | tail -1 || status=1
  for f in q_0.02_1e-3 q_0.1_1e-4 q_0.5_1e-5 target replicas; do
    python3 "$here/tools/record_diff.py" "${opt[@]}" "$2/$f.json" "$3/$f.json" | tail -1 || status=1
  done
  exit $status
fi
bin=$1 out=$2
mkdir -p "$out"
# (a build that has `db migrate` writes the directory layout, grainflow.db/2; an older one a .json file)
db="$out/smoke.json"
"$bin" db migrate --help >/dev/null 2>&1 && db="$out/smoke.gfdb"
"$bin" sweep "$here/sweeps/smoke.json" --threads 2 --db "$db" >"$out/smoke.log" 2>&1
for p in "0.02 1e-3" "0.1 1e-4" "0.5 1e-5"; do
  set -- $p
  "$bin" run --I "$1" --K "$2" --N 1000 --nc 20 --strain 15 --threads 2 --quiet --out "$out/q_$1_$2.json"
done
"$bin" run --I 0.1 --K 1e-3 --N 400 --target-error 0.05 --min-strain 2 --max-strain 6 --threads 2 --quiet --out "$out/target.json"
"$bin" run --I 0.1 --K 1e-3 --N 400 --strain 3 --replicas 3 --threads 2 --quiet --out "$out/replicas.json"
