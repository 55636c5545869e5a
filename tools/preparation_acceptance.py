#!/usr/bin/env python3
"""Issue 32's acceptance test: does the sheared steady state remember how its packing was made?

For every setting of the first database's records made the new way (by default "preparation":
"fire"; with --parameter tiles, a tiled packing), the seeds' mean of each observable in it and in
the records of the same setting made the old way (without that parameter: the compression
method, an untiled packing), each with its standard error from the records' own errors (sqrt(sum err^2) / m:
calibrated against seed scatter in docs/error-bars.md; with 4 seeds the scatter itself has 3
degrees of freedom and is too rough to divide by) and, beside it, from the seeds' scatter
(sd / sqrt(m)); and the difference fire - compression in units of the combined error (z). The packing is forgotten if
|z| stays within what chance gives: |z| > 2 in about 5% of cells, > 3 in 0.3%. Markdown on stdout.
    tools/preparation_acceptance.py results/preparation/acceptance-fire.gfdb \
        results/preparation/acceptance-compression.gfdb [--reference DB ...]
    tools/preparation_acceptance.py results/preparation/tiled-n40000.gfdb \
        results/size-study/control-n40000.gfdb results/size-study/n40000.gfdb --parameter tiles --cell
(two databases: one holds a state point and seed once). --reference adds the compression
records of other databases at the same setting (the calibration's 32 seeds at (0.1, 1e-3),
N = 10^4, say) as a second comparison.
"""
import argparse
import collections
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import error_calibration as calibration  # noqa: E402  tools/: the grouping by setting, its labels
import gfdb  # noqa: E402

OBSERVABLES = ["F", "dv_over_gd", "A", "Psi_gd", "mu_eff", "phi", "Z"]
# issue 33's measurements of the cell's own structure: what a tiled packing might remember
CELL_OBSERVABLES = ["long_wave_share", "D_over_d2gd", "C_yy_first_zero"]


def by_setting(paths):
    """{every parameter but the seed, as JSON: [records]} over the completed records of `paths`"""
    out = collections.defaultdict(list)
    for path in paths:
        for key, recs in calibration.settings_of(gfdb.load(path, full=False)).items():
            out[key].extend(recs)
    return out


def old_twin(key, parameter):
    """the setting made the old way: the same without `parameter`"""
    params = json.loads(key)
    params.pop(parameter)
    return json.dumps(params, sort_keys=True)


def seed_mean(records, name):
    """the seeds' mean, its standard error from the records' errors, from the seeds' scatter
    (None for one seed: its own error is then the comparison's), and the count"""
    obs = [r["result"]["observables"][name] for r in records
           if r["result"]["observables"].get(name, {}).get("value") is not None]
    m = len(obs)
    if m < 1:
        return None
    xs = [o["value"] for o in obs]
    mean = sum(xs) / m
    reported = math.sqrt(sum((o.get("stderr") or 0.0) ** 2 for o in obs)) / m
    if m < 2:
        return mean, reported, None, m
    sd = math.sqrt(sum((x - mean) ** 2 for x in xs) / (m - 1))
    return mean, reported, sd / math.sqrt(m), m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("new_db")
    ap.add_argument("old_dbs", nargs="+", help="the old way's records (and the new way's, if in one database)")
    ap.add_argument("--reference", nargs="*", default=[], help="more databases for the old side")
    ap.add_argument("--parameter", default="preparation", choices=["preparation", "tiles"],
                    help="what is new: FIRE (preparation) or a tiled packing (tiles)")
    ap.add_argument("--cell", action="store_true", help="also the cell's structure: " + ", ".join(CELL_OBSERVABLES))
    args = ap.parse_args()
    observables = OBSERVABLES + (CELL_OBSERVABLES if args.cell else [])
    new_name, old_name = ("fire", "compression") if args.parameter == "preparation" else ("tiled", "untiled")
    own = by_setting([args.new_db] + args.old_dbs)
    ref = by_setting(args.reference)
    is_new = (lambda p: p.get("preparation") == "fire") if args.parameter == "preparation" else (lambda p: "tiles" in p)
    settings = sorted(k for k in own if is_new(json.loads(k)))
    if not settings:
        sys.exit(f"{args.new_db}: no completed record made the new way ({args.parameter})")
    print("Each cell: the seeds' mean +- its error from the records' errors (from the seeds' scatter).")
    print()
    print("| setting | preparation | seeds | " + " | ".join(observables) + " |")
    print("|---|---|---|" + "---|" * len(observables))
    worst = 0.0
    cells = 0
    for s in settings:
        params = json.loads(s)
        label = f"{calibration.label(params)} strain={params['strain']}"
        if args.parameter == "tiles":
            label += f" tiles={params['tiles']}"
        twin = old_twin(s, args.parameter)
        sides = [(old_name, own.get(twin, []))]
        if twin in ref:
            sides.append((old_name + ", --reference", ref[twin]))
        rows = {new_name: own[s]}
        rows.update(dict(sides))
        stats = {name: {o: seed_mean(r, o) for o in observables} for name, r in rows.items()}
        for name, r in rows.items():
            cols = []
            for o in observables:
                st = stats[name][o]
                scatter = "one seed" if st is None or st[2] is None else f"{st[2]:.2g}"
                cols.append("-" if st is None else f"{st[0]:.4g} +- {st[1]:.2g} ({scatter})")
            print(f"| {label} | {name} | {len(r)} | " + " | ".join(cols) + " |")
        for name, _ in sides:
            cols = []
            for o in observables:
                a, b = stats[new_name][o], stats[name][o]
                if a is None or b is None:
                    cols.append("-")
                    continue
                z = (a[0] - b[0]) / math.sqrt(a[1] ** 2 + b[1] ** 2) if a[1] or b[1] else 0.0
                worst = max(worst, abs(z))
                cells += 1
                cols.append(f"{z:+.1f}")
            print(f"| {label} | z, {new_name} - {name} | | " + " | ".join(cols) + " |")
    print()
    print(f"{cells} differences, largest |z| {worst:.1f}; by chance |z| > 2 in about 5% of them and > 3 in 0.3%.")


if __name__ == "__main__":
    main()
