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
  drift     the seeds' mean over windows of strain from the start of shear minus their mean over
            the last half, in its own error: a start-up remnant the window keeps is one-sided

    tools/error_cause.py DB [DB ...] [--fixed-cut STRAIN] [--truncate T1,T2,...] [--markdown F]
"""
import argparse
import collections
import math
import statistics
import sys

import numpy as np

import error_calibration as calibration  # tools/: the grouping by setting, the settings' labels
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


def geyer(x, min_window=0):
    """measure/mean_error.cpp: (mean, stderr, reliable-by-sequence); with min_window > 0 the
    candidate estimator that covers a mode of that many samples: the pairs of autocovariances are
    summed as they come up to that lag, whatever their sign, and the monotone sequence goes on
    from there"""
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
        if 2 * k + 1 < min_window:
            integrated += 2 * pair
            k += 1
            continue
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
    """completed records of every database given, grouped by every parameter but the seed"""
    groups = collections.defaultdict(list)
    for path in paths:
        for key, recs in calibration.settings_of(gfdb.load(path)).items():
            groups[key] += recs
    return groups


def label(p):
    return f"{calibration.label(p)} strain={p['strain']:g}"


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
    # the candidate fix: the window starts no earlier than 3 of the height control's response
    # times after the start of shear (the remnant below is gone by then), nor later than MSER's
    response = recs[0]["result"]["derived"]["pressure_response_time"] * recs[0]["result"]["derived"]["shear_rate"]
    floor = min(int(math.ceil(3 * response * spu)), len(all_series[0]["F"]) // 2)
    row(f"MSER, but not before 3 response times ({3 * response:g} strain)", [estimates(s, max(c, floor)) for s, c in zip(all_series, cuts)])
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
    # ... and one candidate for such an offset: the cell's width L_x, fixed for the run at the end of
    # the isotropic compression (phi L_x L_y is the grains' area, the same for every seed with
    # quantile sizes), so that the seeds shear cells of slightly different shapes
    lx = [1.0 / float(np.mean(s["phi"][c:] * s["L_y"][c:])) for s, c in zip(all_series, cuts)]
    cells = [f"{o} {np.corrcoef([s[o][c:].mean() for s, c in zip(all_series, cuts)], lx)[0, 1]:+.2f}" for o in OBSERVABLES]
    out.append("")
    out.append(f"the cell's width L_x spreads by {np.std(lx) / np.mean(lx) * 100:.2f}% between seeds; correlated over the seeds "
               f"with the values (0 +- {1 / math.sqrt(m):.2f} if it does not matter): " + ", ".join(cells))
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
    # 4. the estimator against the truth of the pooled autocovariance (far less noisy than the
    # seeds' scatter): sqrt(mean stderr^2 / var of the mean), for Geyer's sequence as the records
    # have it and for a window that reaches the height control's response time
    control = int(math.ceil(recs[0]["result"]["derived"]["pressure_response_time"] * recs[0]["result"]["derived"]["shear_rate"] * spu))
    out.append("")
    out.append(f"reported error over the true error of each run's mean (the true one from the autocovariance pooled over the seeds, "
               f"summed to lag {3 * control}), Geyer's sequence as in the records / a window of at least the control's "
               f"response time ({control} samples):")
    out.append("")
    out.append("| run length | " + " | ".join(OBSERVABLES) + " |")
    out.append("|---|" + "---|" * len(OBSERVABLES))
    n_all = min(len(s["F"]) for s in all_series)
    for T in truncations + [None]:
        n = n_all if T is None else int(round(T * spu)) + 1
        if n > n_all:
            continue
        cut_t = [steady_cut({k: v[:n] for k, v in s.items()}) for s in all_series]
        cells = []
        for o in OBSERVABLES:
            X = np.array([s[o][c0:n_all] for s, c0 in zip(all_series, [max(cuts)] * m)])
            y = X - X.mean()
            L = X.shape[1]
            G = np.array([np.mean(y[:, :L - t] * y[:, t:]) for t in range(3 * control + 1)])
            ratios = {0: [], control: []}
            for s, c in zip(all_series, cut_t):
                x = s[o][c:n]
                k = np.arange(1, min(3 * control, len(x) - 1) + 1)
                truth = (G[0] + 2 * np.sum((1 - k / len(x)) * G[1:len(k) + 1])) / len(x)
                for w in ratios:
                    ratios[w].append(geyer(x, w)[1] ** 2 / truth)
            cells.append("/".join(f"{math.sqrt(np.mean(ratios[w])):.2f}" for w in (0, control)))
        out.append(f"| {'whole run' if T is None else f'first {T:g}'} | " + " | ".join(cells) + " |")
    # 5. the start-up remnant: the seeds' mean over windows of strain from the start of shear,
    # against their mean over the last half of the run, in per cent and in its own error
    n_total = min(len(s["F"]) for s in all_series)
    total = (n_total - 1) / spu
    edges = [e for e in (0, 0.5, 1, 2, 3, 5, 8, 12, 16, 20, 30, 40) if e <= total / 2] + [total / 2]
    out.append("")
    out.append(f"the seeds' mean over windows of strain from the start of shear, minus their mean over the last half "
               f"({total / 2:g}-{total:g}), in per cent of it (and in its error, z): a start-up remnant is one-sided")
    out.append("")
    out.append("| strain | " + " | ".join(OBSERVABLES) + " |")
    out.append("|---|" + "---|" * len(OBSERVABLES))
    late = int(round(total / 2 * spu))
    for a, b in zip(edges[:-1], edges[1:]):
        cells = []
        for o in OBSERVABLES:
            ref = np.array([s[o][late:n_total].mean() for s in all_series])
            d = np.array([s[o][int(round(a * spu)):int(round(b * spu))].mean() for s in all_series]) - ref
            cells.append(f"{100 * d.mean() / abs(ref.mean()):+.2f} ({d.mean() / (d.std(ddof=1) / math.sqrt(m)):+.1f})")
        out.append(f"| {a:g}-{b:g} | " + " | ".join(cells) + " |")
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
