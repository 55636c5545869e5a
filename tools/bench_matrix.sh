#!/usr/bin/env bash
# Throughput of the sheared steady state for issue 6's matrix: N in {1e3, 1e4, 1e5} x (I, K) in
# {(0.1, 1e-3), (0.01, 1e-4)} x {1, 2} threads, with the time per step split into neighbour
# search, contact forces, integration, pressure control and measurement, and what the scene
# savings are worth (mu = 0 against mu = 0.5; the Verlet rebuild rule against a rebuild every
# step, from the measured cost of one build). Medians of REPEATS repeats; the packings are cached.
# With MODE = corners (issue 17): the paper grid's corners instead, I in {0.001, 0.9} x K in
# {1e-5, 1e-3} at N = 10^4 and the grid's n_c = 20, beside (0.1, 1e-3), with the force-bearing
# contacts and the listed pairs per grain, so that the cost per particle-step can be read
# against the state point.
# Usage: tools/bench_matrix.sh [REPEATS=3] [OUT=results/bench_matrix.json] [MODE=matrix|corners]
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-3}
out=${2:-results/bench_matrix.json}
mode=${3:-matrix}
[ -x build/grainflow ] || tools/setup.sh
work=${TMPDIR:-/tmp}/grainflow-bench
mkdir -p "$work" "$(dirname "$out")"
: >"$work/matrix.jsonl"
bench() {  # N I K threads [extra flags...]: one JSON line
  local n=$1 i=$2 k=$3 t=$4
  shift 4
  # 0.2 strain from the isotropic packing to the sheared state; at I <= 0.01 a strain unit is
  # 10^5 to 10^6 steps, and the contact network of slow flow is close to the packing's
  local warm=0.2
  awk "BEGIN { exit !($i <= 0.01) }" && warm=0.01
  # FIRE's, the default since issue 32; one per I too, since the skin a packing was made with
  # is in its key and the default skin depends on I (docs/performance.md "The skin")
  local pack="$work/pack_fire_N${n}_K${k}_I${i}$(echo "$*" | tr -d ' -').json"
  local steps=$((20000000 / n))  # about 2e7 particle-steps per repeat
  [ "$steps" -gt 20000 ] && steps=20000
  if [ ! -s "$pack" ]; then
    build/grainflow bench --N "$n" --I "$i" --K "$k" --threads 2 --steps 1 --repeats 1 --warm-strain 0 \
      --prepared-out "$pack" --quiet "$@" >/dev/null
  fi
  build/grainflow bench --N "$n" --I "$i" --K "$k" --threads "$t" --steps "$steps" --repeats "$repeats" \
    --warm-strain "$warm" --prepared-in "$pack" --quiet --json "$@" | tr -d '\n' >>"$work/matrix.jsonl"
  printf '\t%s\n' "$*" >>"$work/matrix.jsonl"
}
if [ "$mode" = corners ]; then
  for point in "0.1 1e-3" "0.001 1e-5" "0.001 1e-3" "0.9 1e-5" "0.9 1e-3"; do
    for t in 1 2; do
      # shellcheck disable=SC2086
      bench 10000 $point "$t" --nc 20
    done
  done
else
  for n in 1000 10000 100000; do
    for point in "0.1 1e-3" "0.01 1e-4"; do
      for t in 1 2; do
        # shellcheck disable=SC2086
        bench "$n" $point "$t"
      done
    done
  done
  bench 10000 0.1 1e-3 1 --mu 0
  bench 10000 0.1 1e-3 2 --mu 0
fi
/usr/bin/python3 - "$work/matrix.jsonl" "$out" "$mode" <<'PY'
import json, statistics, sys
rows = []
for line in open(sys.argv[1]):
    text, extra = line.rstrip("\n").split("\t")
    r = json.loads(text)
    r["extra"] = extra
    rows.append(r)
json.dump(rows, open(sys.argv[2], "w"), indent=1)
def split(r):
    ph = [d["us_per_step"] for d in r["repeat_detail"]]
    return {k: statistics.median(p[k] for p in ph) for k in ph[0]}
print("| N | I | K | flags | threads | particle-steps/s | us/step: neighbour | forces | integrate | pressure | measurement | builds/1000 steps | contacts/grain | list pairs/grain |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    s = split(r)
    builds = statistics.median(d["list_builds"] for d in r["repeat_detail"]) / r["steps"] * 1000
    print(f"| {r['N']} | {r['I']} | {r['K']} | {r['extra'] or '-'} | {r['threads']} | {r['particle_steps_per_s']:.3g} | "
          f"{s['neighbor']:.1f} | {s['forces']:.1f} | {s['integrate']:.1f} | {s['pressure']:.1f} | {s['measurement']:.1f} | {builds:.1f} | "
          f"{r['contacts'] / r['N']:.2f} | {r['pairs_in_list'] / r['N']:.2f} |")
if sys.argv[3] == "corners":
    ref = {r["threads"]: r for r in rows if r["I"] == 0.1 and r["K"] == 0.001}
    print()
    for r in rows:
        if r["threads"] in ref and r is not ref[r["threads"]]:
            q = r["particle_steps_per_s"] / ref[r["threads"]]["particle_steps_per_s"]
            flag = " (more than 20% slower)" if q < 0.8 else ""
            print(f"I={r['I']} K={r['K']} {r['threads']} thread(s): {q:.2f}x the throughput of (0.1, 1e-3){flag}")
    sys.exit(0)
# 2-thread scaling of each configuration, and the scene savings
print()
key = lambda r: (r["N"], r["I"], r["K"], r["extra"])
by = {}
for r in rows:
    by.setdefault(key(r), {})[r["threads"]] = r
for k, v in by.items():
    if 1 in v and 2 in v:
        e = v[2]["particle_steps_per_s"] / (2 * v[1]["particle_steps_per_s"])
        print(f"N={k[0]} I={k[1]} K={k[2]} {k[3] or ''}: 2-thread scaling efficiency {e:.2f}")
for t in (1, 2):
    a, b = by.get((10000, 0.1, 0.001, ""), {}).get(t), by.get((10000, 0.1, 0.001, "--mu 0"), {}).get(t)
    if a and b:
        print(f"mu = 0 skips the tangential spring, torques: {b['particle_steps_per_s'] / a['particle_steps_per_s']:.2f}x "
              f"the throughput of mu = 0.5 ({t} thread(s))")
for k, v in by.items():
    r = v.get(1)
    if not r:
        continue
    s = split(r)
    builds = statistics.median(d["list_builds"] for d in r["repeat_detail"])
    if builds > 0:
        per_build = s["neighbor"] * r["steps"] / builds  # us per build (the check is included)
        print(f"N={k[0]} I={k[1]} K={k[2]} {k[3] or ''}: a build costs {per_build:.0f} us; one every step would add "
              f"{per_build - s['neighbor']:.0f} us/step to {sum(s.values()):.0f} (x{(sum(s.values()) + per_build - s['neighbor']) / sum(s.values()):.2f})")
PY
