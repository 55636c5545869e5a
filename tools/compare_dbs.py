#!/usr/bin/python3
"""Two results databases of the same grid against each other: for each observable, the rms and
largest |z| over the state points both hold, z = (b - a) / hypot(stderr_a, stderr_b). Two
independent runs (other seeds, or other bits) give an rms of 1 when the error bars are right.
Usage: tools/compare_dbs.py A.json B.json
"""
import json
import math
import sys

OBS = ("F", "dv_over_gd", "A", "Psi_gd", "mu_eff", "phi")


def by_parameters(path):
    recs = json.load(open(path))["records"].values()
    return {json.dumps(r["parameters"], sort_keys=True): r for r in recs if r.get("status") == "completed"}


def main():
    a, b = by_parameters(sys.argv[1]), by_parameters(sys.argv[2])
    common = sorted(set(a) & set(b))
    print(f"{len(common)} state points in both\n")
    print("| observable | rms z | max abs z | points with abs z > 2 |")
    print("|---|---|---|---|")
    for o in OBS:
        zs = []
        for k in common:
            x, y = a[k]["result"]["observables"][o], b[k]["result"]["observables"][o]
            se = math.hypot(x["stderr"] or 0.0, y["stderr"] or 0.0)
            if x["value"] is not None and y["value"] is not None and se > 0:
                zs.append((y["value"] - x["value"]) / se)
        if zs:
            rms = math.sqrt(sum(z * z for z in zs) / len(zs))
            print(f"| {o} | {rms:.2f} | {max(abs(z) for z in zs):.2f} | {sum(abs(z) > 2 for z in zs)} |")


if __name__ == "__main__":
    main()
