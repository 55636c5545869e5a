#!/usr/bin/env python3
"""The cell's standing shear waves in each record's psi (docs/model.md section 16, "The cell's
standing shear waves"): the strongest ring's period against the affine shear wave's L_x / c_t,
its weight (its share of <v_y^2>, hence of dv^2), its lifetime and quality factor Q = pi tau / T,
the weight of every ring, and dv without them.

    /usr/bin/python3 tools/ringing_table.py [--grainflow build/grainflow] DB...

The numbers are grainflow's own: `grainflow db export-csv --full` computes each record's
cell_ringing block (run/cell_ringing.cpp), fitted again from its psi curve where the record is older than the
fit in time (2026-12-25; then without errors). Records with no ring of weight 0.01 or more show
"-"; a lifetime marked * outlasts a third of the fit's window (`window_short`).

A second table gives, per softness and cell size, dv's exponent against I over I <= 0.01 with
the rings and without them (dv sqrt(1 - all), dv itself where no ring was found): an unweighted
least-squares slope of the logs of the seeds' means, since dv sqrt(1 - all) has no error of its
own. It says how much of the steepening of n_v with the cell is the cell's ring.
"""
import argparse
import collections
import csv
import io
import math
import subprocess
import sys


def number(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else None


def fmt(v, digits=3, err=None):
    if v is None:
        return "-"
    s = f"{v:.{digits}g}" if abs(v) < 1e4 else f"{v:.3e}"
    return s + (f" +- {err:.2g}" if err is not None else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grainflow", default="build/grainflow")
    ap.add_argument("dbs", nargs="+")
    args = ap.parse_args()
    rows = []
    for db in args.dbs:
        out = subprocess.run([args.grainflow, "db", "export-csv", db, "--full"], check=True, capture_output=True, text=True)
        rows += [r for r in csv.DictReader(io.StringIO(out.stdout)) if r["status"] == "completed"]
    rows.sort(key=lambda r: (float(r["K"]), float(r["I"]), int(r["N"]), int(r["seed"])))
    print("| K | I | N | seed | Z | period [t_i] | L_x/c_t [t_i] | ratio | weight | lifetime [t_i] | Q | all rings | dv/(gd d) | dv sqrt(1 - all) | Psi gd |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        t, t_aff = number(r, "ringing_period"), number(r, "ringing_affine_shear_period")
        w, w_all, dv = number(r, "ringing_weight"), number(r, "ringing_weight_all_peaks"), number(r, "dv_over_gd")
        rest = dv * math.sqrt(1.0 - w_all) if dv is not None and w_all is not None and w_all < 1.0 else None
        ratio = t / t_aff if t is not None and t_aff else None
        print(f"| {float(r['K']):g} | {float(r['I']):g} | {r['N']} | {r['seed']} | {fmt(number(r, 'Z'), 4)} "
              f"| {fmt(t, 4, number(r, 'ringing_period_stderr'))} | {fmt(t_aff, 4)} | {fmt(ratio, 3)} "
              f"| {fmt(w, 3, number(r, 'ringing_weight_stderr'))} "
              f"| {fmt(number(r, 'ringing_lifetime'), 3, number(r, 'ringing_lifetime_stderr'))}{'*' if r.get('ringing_window_short') == '1' else ''} "
              f"| {fmt(number(r, 'ringing_quality'), 2)} | {fmt(w_all, 3, number(r, 'ringing_weight_all_peaks_stderr'))} "
              f"| {fmt(dv, 4)} | {fmt(rest, 4)} | {fmt(number(r, 'Psi_gd'), 3)} |")
    print_ring_free_exponents(rows)
    return 0


def slope(xs, ys):
    """least-squares slope of log y against log x"""
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def print_ring_free_exponents(rows):
    by_cell = collections.defaultdict(lambda: collections.defaultdict(list))  # (K, N) -> I -> [(dv, rest)]
    for r in rows:
        dv, w_all = number(r, "dv_over_gd"), number(r, "ringing_weight_all_peaks")
        if dv is None or float(r["I"]) > 0.01 or (w_all is not None and w_all >= 1.0):
            continue
        rest = dv * math.sqrt(1.0 - w_all) if w_all is not None else dv
        by_cell[(float(r["K"]), int(r["N"]))][float(r["I"])].append((dv, rest))
    print()
    print("dv's exponent against I over I <= 0.01, with the rings and without them (unweighted slope of the seeds' means):")
    print()
    print("| K | N | I's | dv/(gd d) at each I | n_v | dv sqrt(1 - all) at each I | n_v without the rings |")
    print("|---|---|---|---|---|---|---|")
    for (k, n), at in sorted(by_cell.items()):
        i_s = sorted(at)
        if len(i_s) < 3:
            continue
        dv = [sum(a for a, _ in at[i]) / len(at[i]) for i in i_s]
        rest = [sum(b for _, b in at[i]) / len(at[i]) for i in i_s]
        print(f"| {k:g} | {n} | {', '.join(f'{i:g}' for i in i_s)} | {', '.join(fmt(v, 3) for v in dv)} "
              f"| {slope(i_s, dv):+.3f} | {', '.join(fmt(v, 3) for v in rest)} | {slope(i_s, rest):+.3f} |")


if __name__ == "__main__":
    sys.exit(main())
