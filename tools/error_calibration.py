#!/usr/bin/env python3
"""Are grainflow's error bars right? (docs/error-bars.md)

Reads the calibration databases (tools/error_calibration.sh writes them into one folder) and
prints, per observable, the scatter of the seeds' values over the mean reported standard error:

    ratio = sd_seeds(value) / sqrt(mean over seeds of stderr^2)

which is 1 when the errors are right. Its own one-sigma uncertainty is about
ratio / sqrt(2 (m - 1)) for m seeds (the sampling error of a standard deviation). Settings
are pooled by their degrees of freedom. Then: how often the record calls an error approximate
(`reliable: false`), the drift test's alarms and its halves' z values, and, for a database named
`coverage.json`, how often each single-seed fit's 95% interval holds the value fitted on all seeds.

    tools/error_calibration.py results/calibration [--grainflow build/grainflow] [--markdown F]
"""
import argparse
import collections
import json
import math
import os
import random
import subprocess
import sys
import tempfile

import gfdb  # tools/: reads both database layouts

from scipy.stats import chi2

OBSERVABLES = ["F", "F_abs", "dv_over_gd", "A", "da_over_dgd2", "Psi_gd", "beta", "mu_eff", "phi", "Z",
               "sigma_yy_over_P"]
FIT_PARAMETERS = ["alpha", "n_aK", "n_aI", "c_v", "n_v", "c_Psi", "n_Psi", "beta"]


def settings_of(db):
    """completed records grouped by every parameter but the seed"""
    groups = collections.defaultdict(list)
    for rec in db["records"].values():
        if rec.get("status") != "completed":
            continue
        p = dict(rec["parameters"])
        p.pop("seed")
        groups[json.dumps(p, sort_keys=True)].append(rec)
    return groups


def label(params):
    sizes = "" if params.get("size_sampling", "quantiles") == "quantiles" else f" sizes={params['size_sampling']}"
    return f"I={params['I']:g} K={params['K']:g} N={params['N']}{sizes}"


def ratio_of(records, name, min_seeds=3):
    vals, errs, flagged = [], [], 0
    for r in records:
        o = r["result"]["observables"].get(name, {})
        if o.get("value") is None or o.get("stderr") is None:
            continue
        vals.append(o["value"])
        errs.append(o["stderr"])
        flagged += 0 if o.get("reliable", True) else 1
    m = len(vals)
    if m < min_seeds:
        return None
    mean = sum(vals) / m
    sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (m - 1))
    rms = math.sqrt(sum(e * e for e in errs) / m)
    if rms == 0:
        return None
    return {"ratio": sd / rms, "dof": m - 1, "flagged": flagged, "seeds": m, "rel_err": rms / abs(mean) if mean else None}


def fit(grainflow, records, workdir, tag):
    db_path = os.path.join(workdir, f"{tag}.json")
    out_path = os.path.join(workdir, f"{tag}-fit.json")
    with open(db_path, "w") as f:
        json.dump({"schema": "grainflow.db/1", "records": {str(k): r for k, r in enumerate(records)}}, f)
    subprocess.run([grainflow, "fit", "--db", db_path, "--json", out_path], check=True, stdout=subprocess.DEVNULL)
    with open(out_path) as f:
        return json.load(f)


def coverage(grainflow, db):
    """each seed's fit against the fit of all seeds pooled: how often the 95% interval holds it"""
    by_seed = collections.defaultdict(list)
    for rec in db["records"].values():
        if rec.get("status") == "completed":
            by_seed[rec["parameters"]["seed"]].append(rec)
    with tempfile.TemporaryDirectory() as work:
        pooled = fit(grainflow, [r for rs in by_seed.values() for r in rs], work, "pooled")
        singles = [fit(grainflow, rs, work, f"seed{s}") for s, rs in sorted(by_seed.items())]
    out = {}
    for p in FIT_PARAMETERS:
        truth = pooled.get(p, {}).get("value")
        if truth is None:
            continue
        hits = n = 0
        widths = []
        for s in singles:
            e = s.get(p)
            if not e or e.get("value") is None:
                continue
            n += 1
            hits += e["ci95_low"] <= truth <= e["ci95_high"]
            widths.append(e["ci95_high"] - e["ci95_low"])
        if n:
            out[p] = {"covered": hits, "fits": n, "pooled": truth, "median_width": sorted(widths)[len(widths) // 2]}
    return out


BAR = (0.75, 1.33)  # issue 34: every cell that no record calls approximate lies within this
BAR_OBSERVABLES = ["F", "dv_over_gd", "A", "phi", "mu_eff"]


def chance_outside(dof, lo, hi):
    """the probability that right errors give a ratio outside [lo, hi] with dof degrees of freedom
    ((m - 1) ratio^2 is chi^2 with m - 1 degrees of freedom for Gaussian values)"""
    return chi2.cdf(dof * lo * lo, dof) + chi2.sf(dof * hi * hi, dof)


def bar_check(per_setting, say):
    """the cells with 16 seeds or more that no record calls approximate, against BAR"""
    cells = [(row["setting"], o, row["ratios"][o]) for row in per_setting for o in BAR_OBSERVABLES
             if o in row["ratios"] and row["ratios"][o]["seeds"] >= 16 and not row["ratios"][o]["flagged"]]
    if not cells:
        return
    out = [(st, o, r) for st, o, r in cells if not BAR[0] <= r["ratio"] <= BAR[1]]
    expected = sum(chance_outside(r["dof"], *BAR) for _, _, r in cells)
    say()
    say(f"**The bar [{BAR[0]}, {BAR[1]}]** ({', '.join(BAR_OBSERVABLES)}; settings of 16 seeds or more; cells that no "
        f"record calls approximate): {len(cells) - len(out)} of {len(cells)} inside; right errors would leave "
        f"{expected:.1f} outside by chance ({100 * chance_outside(15, *BAR):.0f}% of cells with 16 seeds, "
        f"{100 * chance_outside(47, *BAR):.1f}% with 48).")
    for st, o, r in out:
        lo = chi2.cdf(r["dof"] * r["ratio"] ** 2, r["dof"])
        say(f"- outside: {st}, {o}: {r['ratio']:.2f} with {r['seeds']} seeds (chance of a ratio this far out: "
            f"{2 * min(lo, 1 - lo):.3f})")


COMPARE_OBSERVABLES = ["F", "dv_over_gd", "A", "Psi_gd", "mu_eff", "phi"]  # fit/compare.cpp's, but da (= A / I^2)


def seed_pair_z(recs):
    """db compare's z between two seeds of one setting, for disjoint pairs of seeds"""
    recs = sorted(recs, key=lambda r: r["parameters"]["seed"])
    out = []
    for a, b in zip(recs[0::2], recs[1::2]):
        zs = {}
        for o in COMPARE_OBSERVABLES:
            ea, eb = a["result"]["observables"].get(o, {}), b["result"]["observables"].get(o, {})
            if None in (ea.get("value"), eb.get("value"), ea.get("stderr"), eb.get("stderr")):
                continue
            se = math.hypot(ea["stderr"], eb["stderr"])
            if se > 0:
                zs[o] = (eb["value"] - ea["value"]) / se
        out.append(zs)
    return out


def rms_limit(n, alpha=1e-3, scale=1.25):
    """fit/compare.cpp's default rms bound: scale (errors right to about 25%) times the rms that n
    right z's exceed with probability alpha"""
    return scale * math.sqrt(chi2.isf(alpha, n) / n)


def compare_false_alarms(pairs_z, say):
    """How often `db compare` of two runs of one model calls them different: seed against seed at
    one setting, singly and as grids of P points drawn from distinct settings"""
    settings = [p for p in pairs_z if p]
    if not settings:
        return
    say()
    say("## db compare's false alarms (two seeds of one setting: nothing moved)")
    say()
    say("| observable | seed pairs | sd(z) | P(abs z > 3) | P(abs z > 4) | P(abs z > 5) |")
    say("|---|---|---|---|---|---|")
    for o in COMPARE_OBSERVABLES:
        z = [p[o] for s in settings for p in s if o in p]
        if not z:
            continue
        f = lambda t: sum(abs(v) > t for v in z) / len(z)
        sd = math.sqrt(sum(v * v for v in z) / len(z))
        say(f"| {o} | {len(z)} | {sd:.2f} | {f(3):.4f} | {f(4):.4f} | {f(5):.4f} |")
    rng = random.Random(1)
    say()
    say("Grids of P points, each a seed pair from a different setting (20000 draws): how often a comparison "
        "of the same model calls some observable different, by each rule.")
    say()
    say("| P | rms z > 2 (until 2026-12-21) | any abs z > 5 | rms z > 1.25 x its 0.1% bound (now) | the bound at P |")
    say("|---|---|---|---|---|")
    for P in (1, 4, 8, len(settings)):
        if P > len(settings):
            continue
        fixed = zmax = chi = 0
        for _ in range(20000):
            grid = [rng.choice(s) for s in rng.sample(settings, P)]
            f_any = c_any = z_any = False
            for o in COMPARE_OBSERVABLES:
                z = [p[o] for p in grid if o in p]
                if not z:
                    continue
                rms = math.sqrt(sum(v * v for v in z) / len(z))
                f_any |= rms > 2.0
                c_any |= rms > rms_limit(len(z))
                z_any |= max(abs(v) for v in z) > 5.0
            fixed += f_any
            chi += c_any
            zmax += z_any
        say(f"| {P} | {fixed / 20000:.4f} | {zmax / 20000:.4f} | {chi / 20000:.4f} | {rms_limit(P):.2f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder")
    ap.add_argument("--grainflow", default="build/grainflow")
    ap.add_argument("--markdown", help="also write the tables as markdown here")
    ap.add_argument("--min-seeds", type=int, default=3,
                    help="settings with fewer seeds are left out (2: a pair's ratio is its |z|, 1 degree of freedom)")
    ap.add_argument("--observables", help="comma-separated, instead of the default list (e.g. issue 33's "
                    "D_over_d2gd,long_wave_share)")
    a = ap.parse_args()
    if a.min_seeds < 2:
        sys.exit("error_calibration.py: --min-seeds must be at least 2 (a scatter needs two seeds)")
    if a.observables:
        OBSERVABLES[:] = a.observables.split(",")
    lines = []

    def say(s=""):
        print(s)
        lines.append(s)

    pooled = collections.defaultdict(lambda: [0.0, 0])
    drift_runs = drift_alarms = 0
    halves_z = []
    signed = collections.defaultdict(list)
    per_setting = []
    pairs_z = []  # per setting: [{observable: z}] of disjoint seed pairs, for db compare's thresholds
    cov = None
    names = sorted(os.listdir(a.folder))
    for name in names:
        stem, ext = os.path.splitext(name)
        # a database in either layout; a grainflow.db/1 file once continued as STEM.gfdb is read there
        if ext not in (".json", ".gfdb") or name.endswith("-fit.json") or (ext == ".json" and stem + ".gfdb" in names):
            continue
        try:
            db = gfdb.load(os.path.join(a.folder, name))
        except ValueError:
            continue
        if stem == "coverage":
            cov = coverage(a.grainflow, db)
        for key, recs in settings_of(db).items():
            params = json.loads(key)
            row = {"setting": f"{label(params)} strain={params['strain']:g}", "seeds": len(recs), "ratios": {}}
            for o in OBSERVABLES:
                r = ratio_of(recs, o, a.min_seeds)
                if r:
                    row["ratios"][o] = r
                    pooled[o][0] += r["dof"] * r["ratio"] ** 2
                    pooled[o][1] += r["dof"]
            per_setting.append(row)
            pairs_z.append(seed_pair_z(recs))
            for rec in recs:
                d = rec["result"]["steady_state"]["drift"]
                drift_runs += 1
                drift_alarms += 0 if d["stationary"] else 1
                halves_z += [h["z"] for h in d["halves"].values() if h["z"] is not None]
                for series, h in d["halves"].items():
                    if h["z"] is not None:  # signed: a start-up remnant would make them one-sided
                        signed[series].append(math.copysign(h["z"], h["second_half"] - h["first_half"]))

    say("## Seed scatter / mean reported standard error, per setting (1 = right; +- one sigma)")
    say()
    say("| setting | seeds | " + " | ".join(OBSERVABLES) + " |")
    say("|---|---|" + "---|" * len(OBSERVABLES))
    for row in per_setting:
        cells = []
        for o in OBSERVABLES:
            r = row["ratios"].get(o)
            cells.append("" if r is None else f"{r['ratio']:.2f}" + ("*" if r["flagged"] else ""))
        say(f"| {row['setting']} | {row['seeds']} | " + " | ".join(cells) + " |")
    say()
    say("`*`: at least one seed's record calls this error approximate (`reliable: false`).")
    # with m seeds, (m - 1) ratio^2 is chi^2 with m - 1 degrees of freedom if the errors are right:
    # how many cells a right estimator puts outside [0.6, 1.6] by chance alone
    cells = [(o, row["setting"], r) for row in per_setting for o, r in row["ratios"].items()]
    outside = [(o, st, r) for o, st, r in cells if not 0.6 <= r["ratio"] <= 1.6]
    expected = sum(chi2.cdf(r["dof"] * 0.36, r["dof"]) + chi2.sf(r["dof"] * 2.56, r["dof"]) for _, _, r in cells)
    say()
    say(f"Cells outside [0.6, 1.6]: {len(outside)} of {len(cells)}; right errors would put {expected:.1f} there by "
        f"chance (with m seeds a standard deviation is itself uncertain by 1/sqrt(2 (m - 1)): 27% for 8, 18% for 16).")
    # the settings with enough seeds for a single cell to mean something
    many = [(o, st, r) for o, st, r in cells if r["seeds"] >= 16]
    if many:
        out_many = [c for c in many if not 0.6 <= c[2]["ratio"] <= 1.6]
        exp_many = sum(chi2.cdf(r["dof"] * 0.36, r["dof"]) + chi2.sf(r["dof"] * 2.56, r["dof"]) for _, _, r in many)
        say(f"Of the {len(many)} cells of settings with at least 16 seeds, {len(out_many)} lie outside "
            f"(chance: {exp_many:.1f}).")
    for o, st, r in outside:
        lo = chi2.cdf(r["dof"] * r["ratio"] ** 2, r["dof"])
        say(f"- {st}, {o}: {r['ratio']:.2f} (chance of a ratio this far out: {2 * min(lo, 1 - lo):.3f})")
    bar_check(per_setting, say)
    say()
    say("## Pooled over all settings")
    say()
    say("| observable | ratio | +- | dof | in [0.8, 1.25] | settings outside [0.6, 1.6] |")
    say("|---|---|---|---|---|---|")
    for o in OBSERVABLES:
        s, dof = pooled[o]
        if not dof:
            continue
        r = math.sqrt(s / dof)
        outside = [row["setting"] for row in per_setting
                   if o in row["ratios"] and not 0.6 <= row["ratios"][o]["ratio"] <= 1.6]
        say(f"| {o} | {r:.2f} | {r / math.sqrt(2 * dof):.2f} | {dof} | {'yes' if 0.8 <= r <= 1.25 else 'no'} | "
            f"{', '.join(outside) if outside else 'none'} |")
    say()
    say("## Drift test on these stationary runs")
    say()
    zs = sorted(halves_z)
    if zs:
        frac = lambda t: sum(z >= t for z in zs) / len(zs)
        say(f"{drift_runs} runs, {drift_alarms} flagged non-stationary ({100 * drift_alarms / drift_runs:.1f}%); "
            f"{len(zs)} halves comparisons: median z {zs[len(zs) // 2]:.2f}, largest {zs[-1]:.2f}; "
            f"fraction with z >= 3: {100 * frac(3):.1f}%, >= 4: {100 * frac(4):.1f}%")
        say()
        say("Signed drift (second half minus first, in combined errors): a remnant of the start-up transient "
            "would give a mean away from 0 and an rms above 1.")
        say()
        say("| series | runs | mean signed z | +- | rms z |")
        say("|---|---|---|---|---|")
        for series, v in signed.items():
            m = sum(v) / len(v)
            say(f"| {series} | {len(v)} | {m:+.2f} | {1 / math.sqrt(len(v)):.2f} | "
                f"{math.sqrt(sum(x * x for x in v) / len(v)):.2f} |")
    compare_false_alarms(pairs_z, say)
    if cov:
        say()
        say("## Coverage of the fit's 95% intervals (each seed's sweep fitted alone, against all seeds pooled)")
        say()
        say("| parameter | pooled value | single-seed intervals holding it | coverage | median width |")
        say("|---|---|---|---|---|")
        for p, c in cov.items():
            say(f"| {p} | {c['pooled']:.4g} | {c['covered']} of {c['fits']} | {100 * c['covered'] / c['fits']:.0f}% | "
                f"{c['median_width']:.3g} |")
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
