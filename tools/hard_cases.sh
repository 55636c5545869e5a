#!/usr/bin/env bash
# The hard cases of docs/robustness.md at full size, one `grainflow run` each, then a table of
# the outcomes (exit status, stationarity, sigma_yy/P, phi, F, mu_eff, worst overlap, kinetic
# stress, wall time). About 15 minutes on 2 cores. Usage: tools/hard_cases.sh [OUTDIR]
# (default results/hard_cases); the table goes to standard output and OUTDIR/table.md. The runs
# take the default preparation, FIRE since 2026-12-24; docs/robustness.md's table was made by
# the compression (add --preparation compression to each run to repeat it).
set -u
cd "$(dirname "$0")/.."
bin=build/grainflow
out=${1:-results/hard_cases}
mkdir -p "$out"
[ -x "$bin" ] || tools/setup.sh
run() {  # name, then the run's arguments
  local name=$1
  shift
  local t0 rc
  t0=$(date +%s%N)
  "$bin" run --quiet --threads 2 --out "$out/$name.json" "$@" 2>"$out/$name.err"
  rc=$?
  printf '%s\t%s\t%s\t%s\n' "$name" "$rc" "$((($(date +%s%N) - t0) / 1000000))" "$*" >>"$out/outcomes.tsv"
}
rm -f "$out/outcomes.tsv"
run dilute_I0.9_K1e-3 --N 1000 --I 0.9 --K 1e-3 --strain 10
run dilute_I0.9_K1e-5 --N 1000 --I 0.9 --K 1e-5 --strain 10
run dilute_I0.9_K1e-5_nc5 --N 1000 --I 0.9 --K 1e-5 --strain 10 --nc 5
run corner_I1e-3_K1e-5_default_response --N 500 --I 1e-3 --K 1e-5 --strain 0.05 --samples-per-strain 2000
run corner_I1e-3_K1e-5_fast_response --N 500 --I 1e-3 --K 1e-5 --strain 0.05 --samples-per-strain 2000 \
  --pressure-response 0.01
run frictionless_mu0 --N 1000 --I 0.1 --mu 0 --strain 10
run elastic_e1 --N 1000 --I 0.1 --e 1 --strain 10
run elastic_frictionless_e1_mu0 --N 1000 --I 0.1 --e 1 --mu 0 --strain 20
run size_ratio_10 --N 1000 --I 0.1 --polydispersity 0.8181818181818182 --strain 10
run ten_grains --N 10 --I 0.1 --strain 50
run two_grains --N 2 --I 0.1 --strain 1
/usr/bin/python3 - "$out" <<'PY' | tee "$out/table.md"
import json, os, sys
out = sys.argv[1]
print("| case | exit | stationary | sigma_yy/P | phi | F | mu_eff | max overlap / d_min | max kinetic stress / P | wall [s] |")
print("|---|---|---|---|---|---|---|---|---|---|")
for line in open(os.path.join(out, "outcomes.tsv")):
    name, rc, wall, args = line.rstrip("\n").split("\t")
    path = os.path.join(out, name + ".json")
    if rc != "0" or not os.path.exists(path):
        err = open(os.path.join(out, name + ".err")).read().strip().splitlines()
        print(f"| {name} | {rc} | refused or stopped: {err[-1] if err else ''} | | | | | | | {float(wall) / 1e3:.0f} |")
        continue
    r = json.load(open(path))
    o = r["observables"]
    def v(k, f="{:.3f}"):
        e = o[k]
        s = f.format(e["value"]) if e["value"] is not None else "n/a"
        return s + (f" ± {e['stderr']:.2g}" if e.get("stderr") is not None else "")
    d = r["steady_state"]["drift"]
    worst = max(d["halves"].items(), key=lambda kv: kv[1]["z"])
    st = ("yes" if d["stationary"] else "**no**") + f" (max z {worst[1]['z']:.1f}, {worst[0]})"
    h = r["health"]
    print(f"| {name} | 0 | {st} | {v('sigma_yy_over_P')} | {v('phi', '{:.4f}')} | {v('F')} | {v('mu_eff')} | "
          f"{h['max_overlap_fraction']:.3g} | {h['max_kinetic_stress_over_P']:.3g} | {float(wall) / 1e3:.0f} |")
PY
