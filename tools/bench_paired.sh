#!/usr/bin/env bash
# Two builds of grainflow timed in one sitting, paired: each round runs A, B, B, A (ABBA, so a
# drift of the shared machine falls on both alike) of `grainflow bench` from one prepared packing,
# and the round's ratio is B's mean rate over A's. Prints every measurement, each round's ratio,
# and the median ratio with its range; with the per-phase microseconds a step of the last runs.
# Usage: tools/bench_paired.sh A_BIN B_BIN [ROUNDS=5] [THREADS=1] [N=10000] [I=0.1] [K=1e-3] [NC=20] [SKIN=0.2]
set -euo pipefail
cd "$(dirname "$0")/.."
a=$1 b=$2
rounds=${3:-5} threads=${4:-1} n=${5:-10000} inum=${6:-0.1} k=${7:-1e-3} nc=${8:-20} skin=${9:-0.2}
work=${TMPDIR:-/tmp}/grainflow-bench-paired
mkdir -p "$work"
# FIRE's packing, the default since issue 32: a binary from before it makes and accepts only
# compression's, and refuses this one by its key
# The skin is named: both builds run at one skin (a build from before skin_for and one after
# would otherwise differ in skin at high I, and the packing's key holds it)
pack="$work/pack_fire_N${n}_K${k}_nc${nc}_skin${skin}.json"
common=(--N "$n" --I "$inum" --K "$k" --nc "$nc" --skin "$skin" --seed 1 --quiet)
[ -s "$pack" ] || "$a" bench "${common[@]}" --threads 2 --steps 10 --repeats 1 --warm-strain 0 --prepared-out "$pack" >/dev/null
rate() {  # BIN: one bench's particle-steps per second and its phases [us/step], as JSON fields
  "$1" bench "${common[@]}" --threads "$threads" --steps 2000 --repeats 1 --warm-strain 0.2 --prepared-in "$pack" --json |
    python3 -c 'import json,sys; j=json.load(sys.stdin); p=j["repeat_detail"][0]["us_per_step"]
print(j["particle_steps_per_s"], " ".join(f"{k}={v:.1f}" for k, v in p.items()))'
}
ratios=()
for r in $(seq 1 "$rounds"); do
  ra1=$(rate "$a"); rb1=$(rate "$b"); rb2=$(rate "$b"); ra2=$(rate "$a")
  echo "round=$r A: ${ra1} | ${ra2}"
  echo "round=$r B: ${rb1} | ${rb2}"
  ratio=$(python3 -c "print(($(echo "$rb1" | cut -d' ' -f1) + $(echo "$rb2" | cut -d' ' -f1)) / ($(echo "$ra1" | cut -d' ' -f1) + $(echo "$ra2" | cut -d' ' -f1)))")
  echo "round=$r B/A=$ratio"
  ratios+=("$ratio")
done
python3 -c "import statistics,sys; r=sorted(map(float,sys.argv[1:])); print(f'B/A median {statistics.median(r):.3f} (range {r[0]:.3f}-{r[-1]:.3f}) over {len(r)} ABBA rounds, {sys.argv[0] if False else \"\"}N=$n, I=$inum, K=$k, nc=$nc, $threads thread(s)')" "${ratios[@]}"
