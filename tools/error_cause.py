#!/usr/bin/env python3
"""Why do a setting's seeds scatter more (or less) than its records' errors say? (issue 34,
docs/error-bars.md section 8)

For every setting (the records of one parameter set but the seed) in the databases given, the
records' series are re-estimated as grainflow does (the steady window from MSER on
sigma_yy/P, phi, F and dv, run/steady_window.cpp; Geyer's initial monotone sequence,
measure/mean_error.cpp), first checking that this reproduces each record's own errors, and then
with one thing changed at a time, each a candidate cause:

  record    the records' own estimates (the reference ratio)
  cut=...   one steady start for every seed (the median of their MSER cuts; or a fixed strain):
            if the spread of the cut between seeds is the cause, the ratio moves to 1
  T=...     each run cut to its first T strain units, MSER and Geyer redone on what is left: as
            if the run had been T long (the runs are the same trajectory up to T)
  halves    the correlation between a seed's means over the two halves of its steady window, over
            the seeds: a per-run offset lasting longer than the run makes it positive (right
            errors and no offset: 0 +- 1/sqrt(m))
  drift     the seeds' mean over each strain unit of the window minus their mean over the last
            half, in its own error: a start-up remnant the window keeps

    tools/error_cause.py DB [DB ...] [--fixed-cut STRAIN] [--truncate T1,T2,...] [--markdown F]
"""
import argparse
import collections
import json
import math
import statistics
import sys

import numpy as np

import gfdb  # tools/: reads both database layouts

OBSERVABLES = ["F", "dv_over_gd", "A", "phi", "mu_eff"]
STEADY_SERIES = ["sigma_yy_over_P", "phi", "F", "dv_over_gd"]  # run/steady_window.hpp's kSteadySeries


def mser_cut(s):
    """measure/steady_state.cpp: the d in [0, n/2] minimising the variance of the mean of s[d:]"""
    s = np.asarray(s, dtype=float)
    n = len(s)
    if n < 4:
        return 0
    d = np.arange(n // 2 + 1)
    tail_sum = np.cumsum(s[::-1])[::-1]
    tail_sum2 = np.cumsum((s * s)[::-1])[::-1]
    m = n - d
    stat = (tail_sum2[d] - tail_sum[d] ** 2 / m) / (m * m)
    return int(np.argmin(stat))


def geyer(x):
    """measure/mean_error.cpp: (mean, stderr, reliable-by-sequence)"""
    x = np.asarray(x, dtype=float)
    n = len(x)
    mean = float(x.mean())
    y = x - mean
    g = np.array([np.dot(y[:n - t], y[t:]) / (n - t) for t in range(n // 2 + 2)])
    if not g[0] > 0:
        return mean, 0.0, True
    integrated, previous, k, ended = -g[0], math.inf, 0, False
    while 2 * k + 1 <= n // 2:
        pair = g[2 * k] + g[2 * k + 1]
        if not pair > 0:
            ended = True
            break
        previous = min(previous, pair)
        integrated += 2 * previous
        k += 1
    window = 2 * k - 1 if k > 0 else 0
    integrated = max(integrated, g[0]) * (1 + (2 * window + 1) / n)
    return mean, math.sqrt(integrated / n), ended


def steady_cut(series):
    return max(mser_cut(series[name]) for name in STEADY_SERIES)


def ratio(values, errors):
    m = len(values)
    if m < 3:
        return None
    rms = math.sqrt(sum(e * e for e in errors) / m)
    return statistics.stdev(values) / rms if rms > 0 else None


def settings_of(paths):
    groups = collections.defaultdict(list)
    for path in paths:
        for rec in gfdb.records(path).values():
            if rec.get("status") != "completed":
                continue
            p = dict(rec["parameters"])
            p.pop("seed")
            groups[json.dumps(p, sort_keys=True)].append(rec)
    return groups


def label(p):
    return f"I={p['I']:g} K={p['K']:g} N={p['N']} strain={p['strain']:g}"


def series_of(rec):
    return {k: np.asarray(v, dtype=float) for k, v in rec["result"]["series"].items()}


def estimates(series, cut, upto=None):
    return {name: geyer(series[name][cut:upto]) for name in OBSERVABLES}


def cell(values, errors):
    r = ratio(values, errors)
    return "-" if r is None else f"{r:.2f}"


def analyse(recs, fixed_cut, truncations, out):
    p = dict(recs[0]["parameters"])
    m = len(recs)
    all_series = [series_of(r) for r in recs]
    spu = p["samples_per_strain"]
    cuts = [steady_cut(s) for s in all_series]
    out.append(f"### {label(p)}, {m} seeds")
    out.append("")
    # 1. this script's estimator is grainflow's: each record's error again
    worst = 0.0
    for rec, s, c in zip(recs, all_series, cuts):
        mine = estimates(s, c)
        for name in OBSERVABLES:
            o = rec["result"]["observables"][name]
            if o.get("stderr"):
                worst = max(worst, abs(mine[name][1] - o["stderr"]) / o["stderr"], abs(mine[name][0] - o["value"]) / abs(o["value"]))
    out.append(f"MSER cuts {min(cuts) / spu:.2f}-{max(cuts) / spu:.2f} strain units (median {statistics.median(cuts) / spu:.2f}); "
               f"re-estimated as grainflow does, largest relative difference from the records' own values and errors: {worst:.1e}")
    out.append("")
    out.append("| estimate | " + " | ".join(OBSERVABLES) + " |")
    out.append("|---|" + "---|" * len(OBSERVABLES))

    def row(name, per_seed):
        out.append(f"| {name} | " + " | ".join(cell([e[o][0] for e in per_seed], [e[o][1] for e in per_seed]) for o in OBSERVABLES) + " |")

    row("record (MSER cut per seed)", [estimates(s, c) for s, c in zip(all_series, cuts)])
    common = int(statistics.median(cuts))
    row(f"one cut for all seeds ({common / spu:.2f} strain)", [estimates(s, common) for s in all_series])
    if fixed_cut is not None:
        c = int(round(fixed_cut * spu))
        row(f"fixed cut at {fixed_cut:g} strain", [estimates(s, c) for s in all_series])
    for T in truncations:
        n = int(round(T * spu)) + 1
        if n >= len(all_series[0]["F"]):
            continue
        cut_t = [steady_cut({k: v[:n] for k, v in s.items()}) for s in all_series]
        row(f"first {T:g} strain units, MSER redone", [estimates(s, c, n) for s, c in zip(all_series, cut_t)])
    out.append("")
    # 2. per-run offsets: the halves of the steady window, correlated over the seeds
    cells = []
    for o in OBSERVABLES:
        a, b = [], []
        for s, c in zip(all_series, cuts):
            h = (len(s[o]) - c) // 2
            a.append(s[o][c:c + h].mean())
            b.append(s[o][c + h:c + 2 * h].mean())
        cells.append(f"{np.corrcoef(a, b)[0, 1]:+.2f}")
    out.append(f"halves' means correlated over the seeds (0 +- {1 / math.sqrt(m):.2f} without a per-run offset): " +
               ", ".join(f"{o} {c}" for o, c in zip(OBSERVABLES, cells)))
    # 3. the correlations a run cannot resolve: the autocorrelation pooled over the seeds (each
    # about the seeds' common mean, so that an offset per run shows as a plateau), summed to lag W
    lags = [w for w in (1, 2, 5, 10, 20, 40, 80, 160, 320) if w < (n_min := min(len(s["F"]) - c for s, c in zip(all_series, cuts))) // 2]
    out.append("")
    out.append("integrated autocorrelation time pooled over the seeds, tau(W) = 1/2 + sum of rho to lag W [samples], "
               "against the records' median tau_int:")
    out.append("")
    out.append("| observable | records' median tau_int | " + " | ".join(f"W={w}" for w in lags) + " |")
    out.append("|---|---|" + "---|" * len(lags))
    for o in OBSERVABLES:
        xs = [s[o][c:c + n_min] for s, c in zip(all_series, cuts)]
        grand = np.mean([x.mean() for x in xs])
        g = np.array([np.mean([np.dot(x[:n_min - t] - grand, x[t:] - grand) / (n_min - t) for x in xs]) for t in range(max(lags) + 1)])
        taus = [0.5 + np.sum(g[1:w + 1]) / g[0] for w in lags]
        rec_tau = statistics.median(r["result"]["observables"][o].get("tau_int_samples") or 0 for r in recs)
        out.append(f"| {o} | {rec_tau:.2f} | " + " | ".join(f"{t:.2f}" for t in taus) + " |")
    # 4. the start-up remnant: the seeds' mean per strain unit against the last half's
    out.append("")
    out.append("seeds' mean per strain unit after the median cut, minus the last half's, in its error (a remnant drifts one way):")
    out.append("")
    n_total = min(len(s["F"]) for s in all_series)
    units = int((n_total - common) // spu)
    out.append("| unit | " + " | ".join(OBSERVABLES) + " |")
    out.append("|---|" + "---|" * len(OBSERVABLES))
    late = n_total - (n_total - common) // 2
    for u in range(units):
        lo, hi = common + int(u * spu), common + int((u + 1) * spu)
        z = []
        for o in OBSERVABLES:
            d = [s[o][lo:hi].mean() - s[o][late:n_total].mean() for s in all_series]
            z.append(f"{np.mean(d) / (np.std(d, ddof=1) / math.sqrt(m)):+.1f}")
        out.append(f"| {u + 1} | " + " | ".join(z) + " |")
    out.append("")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dbs", nargs="+")
    ap.add_argument("--fixed-cut", type=float, help="a fixed steady start for every seed [strain units]")
    ap.add_argument("--truncate", default="", help="comma-separated run lengths T [strain units]")
    ap.add_argument("--min-seeds", type=int, default=8)
    ap.add_argument("--markdown", help="also write the output here")
    a = ap.parse_args()
    truncations = [float(t) for t in a.truncate.split(",") if t]
    out = []
    for key, recs in sorted(settings_of(a.dbs).items()):
        if len(recs) >= a.min_seeds:
            analyse(sorted(recs, key=lambda r: r["parameters"]["seed"]), a.fixed_cut, truncations, out)
    text = "\n".join(out)
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    sys.exit(main())
