#!/usr/bin/env bash
# grainflow against LAMMPS (Debian package `lammps`) on the same system, in one sitting:
# N = 10^4, I = 0.1, K = 1e-3, skin 0.2, the same time step (LAMMPS: dt = sqrt(pi/(4 k_n))/50,
# which is grainflow's --nc 76.8 for this sample), 1 and 2 cores, alternating, ROUNDS rounds.
# Prints each measurement, the medians and the ratio grainflow/LAMMPS per core count.
# With GF_BEFORE_BIN=path/to/an/older/grainflow, that build is timed in the same rounds too
# (a before/after table measured in one sitting).
# Usage: tools/bench_vs_lammps.sh [ROUNDS=3] [STEPS=5000]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
steps=${2:-5000}
lammps_dir=${GF_LAMMPS_INPUTS:-../shared/bench/lammps}
[ -x build/grainflow ] || tools/setup.sh
if ! command -v lmp >/dev/null; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq lammps >/dev/null
fi
work=${TMPDIR:-/tmp}/grainflow-bench
mkdir -p "$work"
pack="$work/pack_fire_N10000_K1e-3_nc76.8.json"  # FIRE's, the default since issue 32
common=(--N 10000 --I 0.1 --K 1e-3 --nc 76.8 --skin 0.2 --seed 1 --quiet)
if [ ! -s "$pack" ]; then
  build/grainflow bench "${common[@]}" --threads 2 --steps 10 --repeats 1 --warm-strain 0 --prepared-out "$pack" >/dev/null
fi
log="$work/bench_vs_lammps.log"
: >"$log"
for r in $(seq 1 "$rounds"); do
  for cores in 1 2; do
    g=$(build/grainflow bench "${common[@]}" --threads "$cores" --steps "$steps" --repeats 1 --warm-strain 0.2 \
        --prepared-in "$pack" | sed -n 's/.*particle_steps_per_s=\([0-9.e+]*\).*/\1/p')
    echo "round=$r code=grainflow cores=$cores particle_steps_per_s=$g" | tee -a "$log"
    if [ -n "${GF_BEFORE_BIN:-}" ]; then
      g=$("$GF_BEFORE_BIN" bench "${common[@]}" --threads "$cores" --steps "$steps" --repeats 1 --warm-strain 0.2 \
          --prepared-in "$pack" | sed -n 's/.*particle_steps_per_s=\([0-9.e+]*\).*/\1/p')
      echo "round=$r code=before cores=$cores particle_steps_per_s=$g" | tee -a "$log"
    fi
    l=$("$lammps_dir/bench.sh" "$cores" "$steps" | sed -n 's/.*particle_steps_per_s=\([0-9.e+]*\).*/\1/p')
    echo "round=$r code=lammps cores=$cores particle_steps_per_s=$l" | tee -a "$log"
  done
done
python3 - "$log" <<'PY'
import re, statistics, sys
rows = [dict(kv.split("=") for kv in line.split()) for line in open(sys.argv[1]) if line.strip()]
def median(code, cores):
    return statistics.median(float(r["particle_steps_per_s"]) for r in rows if r["code"] == code and r["cores"] == cores)
for cores in ("1", "2"):
    g, l = median("grainflow", cores), median("lammps", cores)
    print(f"cores={cores}: grainflow {g:.3g}, LAMMPS {l:.3g} particle-steps/s (medians), ratio {g / l:.2f}")
    if any(r["code"] == "before" for r in rows):
        b = median("before", cores)
        print(f"cores={cores}: before {b:.3g} particle-steps/s, ratio to LAMMPS {b / l:.2f}; after/before {g / b:.2f}")
PY
