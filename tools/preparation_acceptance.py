#!/usr/bin/env python3
"""Issue 32's acceptance test: does the sheared steady state remember how its packing was made?

For every setting of the FIRE database's records ("preparation": "fire"), the seeds' mean of each
observable in it and in the compression method's records of the same setting (no "preparation"
parameter), each with its standard error from the records' own errors (sqrt(sum err^2) / m:
calibrated against seed scatter in docs/error-bars.md; with 4 seeds the scatter itself has 3
degrees of freedom and is too rough to divide by) and, beside it, from the seeds' scatter
(sd / sqrt(m)); and the difference fire - compression in units of the combined error (z). The packing is forgotten if
|z| stays within what chance gives: |z| > 2 in about 5% of cells, > 3 in 0.3%. Markdown on stdout.
    tools/preparation_acceptance.py results/preparation/acceptance-fire.gfdb \
        results/preparation/acceptance-compression.gfdb [--reference DB ...]
(two databases: one holds a state point and seed once). --reference adds the compression
records of other databases at the same setting (the calibration's 32 seeds at (0.1, 1e-3),
N = 10^4, say) as a second comparison.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gfdb  # noqa: E402

OBSERVABLES = ["F", "dv_over_gd", "A", "Psi_gd", "mu_eff", "phi", "Z"]
# what a record's setting is, apart from its seed and its preparation
SETTING = ["I", "K", "N", "strain", "nc", "samples_per_strain", "pressure_response_strain"]


def setting_of(parameters):
    return tuple(parameters.get(k) for k in SETTING)


def groups(paths):
    """{(setting, preparation): {seed: observables}} over the completed records of `paths`"""
    out = {}
    for path in paths:
        for entry in gfdb.load(path, full=False)["records"].values():
            if entry.get("status") != "completed":
                continue
            par = entry["parameters"]
            key = (setting_of(par), par.get("preparation", "compression"))
            out.setdefault(key, {})[par["seed"]] = entry["result"]["observables"]
    return out


def seed_mean(by_seed, name):
    """the seeds' mean, its standard error from the records' errors, from the seeds' scatter,
    and the count"""
    obs = [o[name] for o in by_seed.values() if name in o and o[name].get("value") is not None]
    m = len(obs)
    if m < 2:
        return None
    xs = [o["value"] for o in obs]
    mean = sum(xs) / m
    sd = math.sqrt(sum((x - mean) ** 2 for x in xs) / (m - 1))
    reported = math.sqrt(sum(o.get("stderr", 0.0) ** 2 for o in obs)) / m
    return mean, reported, sd / math.sqrt(m), m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("fire_db")
    ap.add_argument("compression_db")
    ap.add_argument("--reference", nargs="*", default=[], help="more databases for the compression side")
    args = ap.parse_args()
    own = groups([args.fire_db, args.compression_db])
    ref = groups(args.reference) if args.reference else {}
    settings = sorted({s for s, prep in own if prep == "fire"})
    if not settings:
        sys.exit(f"{args.fire_db}: no completed record made with --preparation fire")
    print("Each cell: the seeds' mean +- its error from the records' errors (from the seeds' scatter).")
    print()
    print("| setting | preparation | seeds | " + " | ".join(OBSERVABLES) + " |")
    print("|---|---|---|" + "---|" * len(OBSERVABLES))
    worst = 0.0
    cells = 0
    for s in settings:
        label = " ".join(f"{k}={v}" for k, v in zip(SETTING[:4], s[:4]))
        new = own.get((s, "fire"), {})
        sides = [("compression", own.get((s, "compression"), {}))]
        if (s, "compression") in ref:
            sides.append(("compression, --reference", ref[(s, "compression")]))
        rows = {"fire": new}
        rows.update(dict(sides))
        stats = {name: {o: seed_mean(r, o) for o in OBSERVABLES} for name, r in rows.items()}
        for name, r in rows.items():
            cols = []
            for o in OBSERVABLES:
                st = stats[name][o]
                cols.append("-" if st is None else f"{st[0]:.4g} +- {st[1]:.2g} ({st[2]:.2g})")
            print(f"| {label} | {name} | {len(r)} | " + " | ".join(cols) + " |")
        for name, _ in sides:
            cols = []
            for o in OBSERVABLES:
                a, b = stats["fire"][o], stats[name][o]
                if a is None or b is None:
                    cols.append("-")
                    continue
                z = (a[0] - b[0]) / math.sqrt(a[1] ** 2 + b[1] ** 2) if a[1] or b[1] else 0.0
                worst = max(worst, abs(z))
                cells += 1
                cols.append(f"{z:+.1f}")
            print(f"| {label} | z, fire - {name} | | " + " | ".join(cols) + " |")
    print()
    print(f"{cells} differences, largest |z| {worst:.1f}; by chance |z| > 2 in about 5% of them and > 3 in 0.3%.")


if __name__ == "__main__":
    main()
