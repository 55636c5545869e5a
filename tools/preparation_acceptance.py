#!/usr/bin/env python3
"""Issue 32's acceptance test: does the sheared steady state remember how its packing was made?

For every state point of a database that holds records made from both preparations (the
compression method: no "preparation" parameter; FIRE: "preparation": "fire"), the seeds' mean of
each observable, its standard error from the seeds' scatter (sd / sqrt(m)), and the difference
new - old in units of the combined error (z). The preparation is forgotten if |z| stays within
what chance gives: |z| > 2 in about 5% of cells, > 3 in 0.3%. Markdown on stdout.
    tools/preparation_acceptance.py results/preparation/acceptance.gfdb [--reference DB ...]
--reference adds the compression records of other databases at the same settings (the
calibration's 32 seeds at (0.1, 1e-3), N = 10^4, say) to the old side.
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
    """the seeds' mean, its standard error from their scatter, and the count"""
    xs = [o[name]["value"] for o in by_seed.values() if name in o and o[name].get("value") is not None]
    m = len(xs)
    if m < 2:
        return None
    mean = sum(xs) / m
    sd = math.sqrt(sum((x - mean) ** 2 for x in xs) / (m - 1))
    return mean, sd / math.sqrt(m), m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("db")
    ap.add_argument("--reference", nargs="*", default=[], help="more databases for the compression side")
    args = ap.parse_args()
    own = groups([args.db])
    ref = groups(args.reference) if args.reference else {}
    settings = sorted({s for s, prep in own if prep == "fire"})
    if not settings:
        sys.exit(f"{args.db}: no record made with --preparation fire")
    print("| setting | preparation | seeds | " + " | ".join(OBSERVABLES) + " |")
    print("|---|---|---|" + "---|" * len(OBSERVABLES))
    worst = 0.0
    cells = 0
    for s in settings:
        label = " ".join(f"{k}={v}" for k, v in zip(SETTING[:4], s[:4]))
        new = own.get((s, "fire"), {})
        sides = [("compression", own.get((s, "compression"), {}))]
        if (s, "compression") in ref:
            merged = dict(ref[(s, "compression")])
            merged.update({("own", k): v for k, v in sides[0][1].items()})
            sides.append(("compression, with --reference", merged))
        rows = {"fire": new}
        rows.update(dict(sides))
        stats = {name: {o: seed_mean(r, o) for o in OBSERVABLES} for name, r in rows.items()}
        for name, r in rows.items():
            cols = []
            for o in OBSERVABLES:
                st = stats[name][o]
                cols.append("-" if st is None else f"{st[0]:.4g} +- {st[1]:.2g}")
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
