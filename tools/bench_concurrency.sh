#!/usr/bin/env bash
# What the sweep scheduler chooses between on 2 cores, in particle-steps/s: one job on 2 threads
# (A), two jobs on 1 thread each at once (B, their rates summed), one job on 1 thread (C).
# `grainflow bench` at (0.1, 1e-3), n_c = 20, from one prepared packing a size, 3 rounds; the
# medians and the ratios B/A and A/C at the end. Run it on an otherwise idle machine.
# Usage: tools/bench_concurrency.sh [GRAINFLOW_BINARY] [N ...]   (default build/grainflow 10000 40000 160000)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/grainflow}
[ $# -gt 0 ] && shift
sizes=${*:-10000 40000 160000}
out=${TMPDIR:-/tmp}/grainflow-bench-concurrency
mkdir -p "$out"
rate() { sed -n 's/.*"particle_steps_per_s": *\([0-9.e+]*\).*/\1/p' "$1" | head -1; }
for n in $sizes; do
  steps=$((40000000 / n))  # about 4e7 particle-steps a repeat
  pack=$out/pack_fire_$n.json  # FIRE's, the default preparation
  common=(--N "$n" --I 0.1 --K 1e-3 --nc 20 --seed 1 --quiet --json --steps "$steps" --repeats 3 --warm-strain 0.02)
  [ -s "$pack" ] || "$bin" bench --N "$n" --I 0.1 --K 1e-3 --nc 20 --seed 1 --quiet --threads 2 --steps 1 --repeats 1 \
    --warm-strain 0 --prepared-out "$pack" >/dev/null
  for round in 1 2 3; do
    "$bin" bench "${common[@]}" --threads 2 --prepared-in "$pack" >"$out/a_${n}_$round.json"
    "$bin" bench "${common[@]}" --threads 1 --prepared-in "$pack" >"$out/b1_${n}_$round.json" &
    "$bin" bench "${common[@]}" --threads 1 --prepared-in "$pack" >"$out/b2_${n}_$round.json"
    wait
    "$bin" bench "${common[@]}" --threads 1 --prepared-in "$pack" >"$out/c_${n}_$round.json"
    echo "N=$n round $round: A $(rate "$out/a_${n}_$round.json"); B $(rate "$out/b1_${n}_$round.json") + $(rate "$out/b2_${n}_$round.json"); C $(rate "$out/c_${n}_$round.json")"
  done
done
/usr/bin/python3 - "$out" $sizes <<'PY'
import json, statistics as st, sys
out, sizes = sys.argv[1], sys.argv[2:]
rate = lambda f: json.load(open(f"{out}/{f}.json"))["particle_steps_per_s"]
for n in sizes:
    a = [rate(f"a_{n}_{r}") for r in (1, 2, 3)]
    b = [rate(f"b1_{n}_{r}") + rate(f"b2_{n}_{r}") for r in (1, 2, 3)]
    c = [rate(f"c_{n}_{r}") for r in (1, 2, 3)]
    print(f"N={n}: A {st.median(a):.3g}  B {st.median(b):.3g}  C {st.median(c):.3g}  "
          f"B/A {st.median([y / x for x, y in zip(a, b)]):.2f}  A/C {st.median([x / z for x, z in zip(a, c)]):.2f}")
PY
