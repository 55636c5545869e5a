#!/usr/bin/env bash
# Issue 32's bar at high I: (0.9, 1e-3) against (0.1, 1e-3), N = 10^4, n_c = 20, on THREADS
# threads, each at its default skin (skin_for: 0.45 and 0.2) and (0.9, 1e-3) also at skin 0.2,
# alternated within each of ROUNDS rounds so that a drift of the shared machine falls on all
# alike. Prints the medians of particle-steps/s and the ratio of (0.9)'s to (0.1)'s, by the
# medians and as the median of the rounds' ratios (docs/performance.md "The skin").
# Usage: tools/bench_high_i.sh [ROUNDS=6] [THREADS=2] [BIN=build/grainflow]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-6} threads=${2:-2} bin=${3:-build/grainflow}
[ -x "$bin" ] || tools/setup.sh
work=${TMPDIR:-/tmp}/grainflow-bench-high-i
mkdir -p "$work"
common=(--N 10000 --K 1e-3 --nc 20 --seed 1 --preparation fire --quiet)
# a packing per setting: the skin is in a packing's key
pack() { echo "$work/pack_N10000_K1e-3_nc20_$1.json"; }
for cfg in "0.1 default" "0.9 default" "0.9 0.2"; do
  set -- $cfg
  skin=(); [ "$2" != default ] && skin=(--skin "$2")
  # made at the run's own I, so that it has the skin the run will have
  [ -s "$(pack "$1_$2")" ] || "$bin" bench --I "$1" "${common[@]}" "${skin[@]}" --threads 2 --steps 1 --repeats 1 \
    --warm-strain 0 --prepared-out "$(pack "$1_$2")" >/dev/null
done
: >"$work/rates.txt"
for r in $(seq 1 "$rounds"); do
  for cfg in "0.1 default" "0.9 default" "0.9 0.2" "0.1 default" "0.9 default"; do
    set -- $cfg
    skin=(); [ "$2" != default ] && skin=(--skin "$2")
    rate=$("$bin" bench --I "$1" "${common[@]}" "${skin[@]}" --threads "$threads" --steps 2000 --repeats 3 \
      --warm-strain 0.1 --prepared-in "$(pack "$1_$2")" --json | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["particle_steps_per_s"])')
    echo "$r $1 $2 $rate" >>"$work/rates.txt"
  done
done
/usr/bin/python3 - "$work/rates.txt" <<'PY'
import collections, statistics as st, sys
rates = collections.defaultdict(list); rounds = collections.defaultdict(lambda: collections.defaultdict(list))
for line in open(sys.argv[1]):
    r, i, s, v = line.split()
    rates[(i, s)].append(float(v)); rounds[r][(i, s)].append(float(v))
for k, v in sorted(rates.items()):
    print(f"I = {k[0]}, skin {k[1]}: {st.median(v):.3e} particle-steps/s (median of {len(v)})")
ref = st.median(rates[("0.1", "default")])
for s in ("default", "0.2"):
    print(f"(0.9, skin {s}) / (0.1): {st.median(rates[('0.9', s)]) / ref:.2f} by the medians")
per = [st.median(v[("0.9", "default")]) / st.median(v[("0.1", "default")]) for v in rounds.values()]
print(f"(0.9, default skin) / (0.1), the rounds' ratios: {' '.join(f'{x:.2f}' for x in per)}; median {st.median(per):.2f}")
PY
