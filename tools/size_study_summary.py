#!/usr/bin/env python3
"""Issue 33's size study, summarised: the seeds of each (I, N) combined, each observable against
the cell, its large-cell limit where three sizes or more allow a fit in 1/L, and the low-I
exponents at each N against the paper's (eqs. 3-6) and Kharel & Rognon's (PRL 119, 178001).

    /usr/bin/python3 tools/size_study_summary.py results/size-study/*.gfdb > results/reproduction/size-study.md

Every number comes from the records: a seed mean's error is the records' errors combined
(sqrt(sum e^2) / n; calibrated against seed scatter for dv, F, A, Psi: docs/error-bars.md), and
the seeds' own scatter over sqrt(n) is shown beside it when there are two seeds or more. The
comparisons and fits use the larger of the two: D's error in records made before 2026-12-22
is too small (docs/model.md section 16), and two seeds' scatter is rough.
"""
import math
import os
import sys

import numpy as np
from scipy import optimize, stats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gfdb  # noqa: E402

# (observable, column header, the law's exponent in I at low I and whose law it is); F enters as F - 1
OBSERVABLES = [
    ("dv_over_gd", "dv/(gd d)", -0.5, "paper eq. 5"),
    ("F", "F", 0.75, "paper eq. 3 (F - 1)"),
    ("A", "A", None, None),
    ("da_over_dgd2", "da/(d gd^2)", -1.25, "paper eq. 6"),
    ("Psi_gd", "Psi gd", 0.5, "paper eq. 4"),
    ("C_yy_first_zero", "zero of C_yy [d]", -0.5, "Kharel & Rognon, l ~ d I^-1/2"),
    ("long_wave_share", "long-wave share", None, None),
    ("D_over_d2gd", "D/(d^2 gd)", -0.5, "Kharel & Rognon, D ~ d^2 (gd/t_i)^1/2"),
]
# a seed mean "has stopped moving" when the next larger cell agrees within this many combined errors
AGREE_Z = 2.0
LOW_I = 0.01  # the low-I laws are fitted over I <= LOW_I


def value_error(o):
    """(value, error) of an observable, or None without a value or an error bar"""
    if not isinstance(o, dict) or o.get("value") is None or o.get("stderr") is None:
        return None
    return float(o["value"]), float(o["stderr"])


def load(paths):
    """{(I, N): [record, ...]} of the completed records, K = 1e-3 and 1e-4 alike (K kept in the key)"""
    groups = {}
    for path in paths:
        for r in gfdb.load(path)["records"].values():  # whole: the cell's width is in velocity_field
            if r.get("status") != "completed":
                continue
            p = r["parameters"]
            groups.setdefault((p["K"], p["I"], p["N"]), []).append(r)
    return groups


def cell_width(records):
    """the cell's mean width L_x [d] over the records: the velocity field's grid times its cell (L_x
    is set when the cell is prepared; the height control moves only L_y)"""
    widths = [f["grid"][0] * f["cell"][0] for f in (r["result"].get("velocity_field") or {} for r in records)
              if "grid" in f]
    return float(np.mean(widths)) if widths else float("nan")


def seed_mean(records, name):
    """(mean, error from the records' errors, scatter error or None, seeds) of one observable"""
    ve = [value_error(r["result"]["observables"].get(name)) for r in records]
    ve = [x for x in ve if x is not None]
    if not ve:
        return None
    v = np.array([x[0] for x in ve])
    e = np.array([x[1] for x in ve])
    n = len(v)
    scatter = float(np.std(v, ddof=1) / math.sqrt(n)) if n > 1 else None
    return float(v.mean()), float(math.sqrt((e**2).sum()) / n), scatter, n


def fit_error(m):
    """the error a comparison or a fit uses: the larger of the records' and the seeds' scatter"""
    return max(m[1], m[2] or 0.0)


def fmt(m):
    if m is None:
        return "-"
    mean, err, scatter, _ = m
    s = f"{mean:.4g} ± {err:.2g}"
    return s + (f" ({scatter:.2g})" if scatter is not None else "")


def weighted_line(x, y, e):
    """weighted least squares y = a + b x: (a, b, cov, chi2, dof), cov scaled by chi2/dof when
    that exceeds 1 (the scatter about the line is then larger than the errors say)"""
    w = 1.0 / np.asarray(e) ** 2
    X = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(X.T @ (X * w[:, None]))
    a, b = cov @ (X.T @ (w * y))
    chi2 = float((w * (y - a - b * x) ** 2).sum())
    dof = len(x) - 2
    return float(a), float(b), cov * max(1.0, chi2 / dof), chi2, dof


def interval(b, err, dof):
    """the 95% interval of a fitted parameter: Student's t with the fit's degrees of freedom"""
    q = float(stats.t.ppf(0.975, dof))
    return f"[{b - q * err:+.3f}, {b + q * err:+.3f}]"


def line_with_x_errors(x, y, ex, ey):
    """y = a + b x with errors in both: b minimises the effective-variance chi2
    sum (y - a - b x)^2 / (ey^2 + b^2 ex^2), a its weighted intercept at that b; b's error from the
    chi2's curvature (chi2 rises by 1 at b +- error), scaled by chi2/dof when that exceeds 1"""
    def chi2(b):
        w = 1.0 / (ey**2 + (b * ex) ** 2)
        a = float((w * (y - b * x)).sum() / w.sum())
        return float((w * (y - a - b * x) ** 2).sum())
    b0 = weighted_line(x, y, ey)[1]
    # bounded: where x spreads no more than its errors, the chi2 keeps falling as |b| grows (all
    # the scatter goes into b^2 ex^2) and the slope has no minimum; None then
    span = 50.0 * max(1.0, abs(b0))
    b = optimize.minimize_scalar(chi2, bounds=(b0 - span, b0 + span), method="bounded").x
    h = 1e-3 * max(1.0, abs(b))
    curvature = (chi2(b + h) - 2.0 * chi2(b) + chi2(b - h)) / h**2
    dof = len(x) - 2
    if not curvature > 0.0 or abs(b - b0) > 0.99 * span:
        return None
    return float(b), math.sqrt(2.0 / curvature * max(1.0, chi2(b) / dof)), chi2(b), dof


# run/finite_size.hpp's thresholds, for the records written before the verdict or before its slope
LARGE_ENOUGH_AT_MOST, TOO_SMALL_FROM, SLOPE_TOO_SMALL_AT_MOST = 0.08, 0.26, -0.5


def long_wave_slope(record):
    """measure/velocity_field.hpp's long_wave_slope from the record's E(k): the least-squares slope of
    ln E_b against ln b over shells 1-4 (the record's own where it has one)"""
    own = (record["result"]["observables"].get("long_wave_slope") or {}).get("value")
    if own is not None:
        return own
    e = (record["result"].get("velocity_field") or {}).get("E_k")
    if not e or len(e) <= 4 or min(e[1:5]) <= 0:
        return None
    return float(np.polyfit(np.log(np.arange(1, 5)), np.log(e[1:5]), 1)[0])


def energy_length(record):
    """2 pi / k at the peak of k E(k), the wavelength that holds the most fluctuation energy per
    ln k (the integral length of turbulence); the cell's own size where E(k) has not turned over"""
    vf = record["result"].get("velocity_field") or {}
    k, e = np.array(vf.get("k", [])), np.array(vf.get("E_k", []))
    if len(k) < 3:
        return None
    b = 1 + int(np.argmax(k[1:] * e[1:]))
    return float(2.0 * math.pi / k[b])


def verdict(record):
    """the record's finite-size verdict; for one written before the verdict or its slope, the same rule
    from its share and its E(k), marked"""
    res = record["result"]
    own = res.get("finite_size") or {}
    if own.get("long_wave_slope") is not None:
        return own["verdict"]
    share = (res["observables"].get("long_wave_share") or {}).get("value")
    if share is None:
        return "not_measured"
    slope = long_wave_slope(record)
    small = share >= TOO_SMALL_FROM or (slope is not None and slope <= SLOPE_TOO_SMALL_AT_MOST)
    v = "too_small" if small else "large_enough" if share <= LARGE_ENOUGH_AT_MOST else "undecided"
    return v + " (from its share and E(k))"


def verdicts(records):
    return ", ".join(sorted({verdict(r) for r in records}))


def against_n(groups, k, i):
    """the table of one I: every observable's seed mean against N"""
    ns = sorted(n for (kk, ii, n) in groups if kk == k and ii == i)
    out = [f"#### (I, K) = ({i:g}, {k:g})", "",
           "| N | L_x [d] | seeds | strain a seed | " + " | ".join(h for _, h, _, _ in OBSERVABLES) +
           " | slope of E(k), each seed | 2 pi / k at the peak of k E(k) [d], each seed | verdict |",
           "|" + "---|" * (7 + len(OBSERVABLES))]
    for n in ns:
        rec = groups[(k, i, n)]
        strain = np.mean([r["result"]["run_length"]["sheared_strain"] for r in rec])
        cells = [fmt(seed_mean(rec, name)) for name, _, _, _ in OBSERVABLES]
        slopes = [x for x in (long_wave_slope(r) for r in rec) if x is not None]
        cells.append(", ".join(f"{x:+.2f}" for x in slopes) or "-")
        lengths = [x for x in (energy_length(r) for r in rec) if x is not None]
        cells.append(", ".join(f"{x:.3g}" for x in lengths) or "-")
        out.append(f"| {n} | {cell_width(rec):.1f} | {len(rec)} | {strain:.1f} | " + " | ".join(cells) +
                   f" | {verdicts(rec)} |")
    out.append("")
    return out, ns


def limit_lines(groups, k, i, ns):
    """per observable: the change between the two largest cells, and the 1/L_x fit from three sizes"""
    out = []
    if len(ns) < 2:
        return out
    out += [f"Against the cell at I = {i:g}: the change from N = {ns[-2]} to {ns[-1]} in combined errors (z, each "
            f"the larger of the records' error and the seeds' scatter), and, from three sizes or more, the limit a "
            f"of a + b / L_x (weighted least squares; its error scaled by sqrt(chi2/dof) when that exceeds 1) beside "
            f"the other form the data may take, a + c ln L_x (no limit: the growth of a quantity whose spectrum goes "
            f"as k^-1 down to the cell's size), with c and each fit's chi2/dof.", "",
            "| observable | change | z | moving | limit of a + b / L_x | chi2/dof | c of a + c ln L_x | chi2/dof |",
            "|---|---|---|---|---|---|---|---|"]
    for name, head, _, _ in OBSERVABLES:
        means = [(n, seed_mean(groups[(k, i, n)], name)) for n in ns]
        means = [(n, m) for n, m in means if m is not None]
        if len(means) < 2:
            continue
        (na, a), (nb, b) = means[-2], means[-1]
        z = (b[0] - a[0]) / math.hypot(fit_error(a), fit_error(b))
        rel = (b[0] - a[0]) / abs(a[0]) if a[0] else float("nan")
        # an observable the largest cells lack (too short a run for it) compares the largest that have it
        between = "" if (na, nb) == (ns[-2], ns[-1]) else f" (N = {na} to {nb})"
        limit, chi, growth, chi_log = "-", "-", "-", "-"
        if len(means) >= 3:
            widths = np.array([cell_width(groups[(k, i, n)]) for n, _ in means])
            y = np.array([m[0] for _, m in means])
            e = np.array([fit_error(m) for _, m in means])
            a0, _, cov, chi2, dof = weighted_line(1.0 / widths, y, e)
            limit, chi = f"{a0:.4g} ± {math.sqrt(cov[0, 0]):.2g}", f"{chi2 / dof:.2f}"
            _, c, cov, chi2, dof = weighted_line(np.log(widths), y, e)
            growth, chi_log = f"{c:+.3g} ± {math.sqrt(cov[1, 1]):.2g}", f"{chi2 / dof:.2f}"
        out.append(f"| {head} | {100 * rel:+.1f}%{between} | {z:+.1f} | {'yes' if abs(z) > AGREE_Z else 'no'} | {limit} | {chi} "
                   f"| {growth} | {chi_log} |")
    out.append("")
    return out


def exponents(groups, k):
    """at each N: the exponent in I of every law over I <= LOW_I, where three I's or more are there"""
    out = ["### The low-I exponents at each cell size", "",
           f"Weighted least squares of log(y) against log(I) over I <= {LOW_I:g} (F as F - 1), errors from the "
           f"fit scaled by sqrt(chi2/dof) when that exceeds 1; the interval is 95% by Student's t with the fit's "
           f"degrees of freedom (4.30 errors for 4 I's).", "",
           "| N | law | I's | exponent | 95% interval | law's exponent | chi2/dof |", "|---|---|---|---|---|---|---|"]
    sizes = sorted({n for (kk, _, n) in groups if kk == k})
    for n in sizes:
        iis = sorted(i for (kk, i, nn) in groups if kk == k and nn == n and i <= LOW_I)
        for name, head, law, who in OBSERVABLES:
            if law is None:
                continue
            pts = []
            for i in iis:
                m = seed_mean(groups[(k, i, n)], name)
                if m is None:
                    continue
                y = m[0] - 1.0 if name == "F" else m[0]
                if y > 0 and fit_error(m) > 0:
                    pts.append((math.log(i), math.log(y), fit_error(m) / y))
            if len(pts) < 3:
                continue
            x, y, e = (np.array(c) for c in zip(*pts))
            _, b, cov, chi2, dof = weighted_line(x, y, e)
            err = math.sqrt(cov[1, 1])
            label = head + (" - 1" if name == "F" else "")
            out.append(f"| {n} | {label} | {len(pts)} | {b:+.3f} ± {err:.3f} | {interval(b, err, dof)} "
                       f"| {law:+.2f} ({who}) | {chi2 / dof:.2f} |")
        # Kharel & Rognon's D ~ l d gd: the exponent of D/(d^2 gd) against the length, 1 if it holds;
        # both have errors, so the weights are the effective variance e_y^2 + b^2 e_x^2 (iterated)
        pts = []
        for i in iis:
            d, z = seed_mean(groups[(k, i, n)], "D_over_d2gd"), seed_mean(groups[(k, i, n)], "C_yy_first_zero")
            if d and z and d[0] > 0 and z[0] > 0:
                pts.append((math.log(z[0]), math.log(d[0]), fit_error(z) / z[0], fit_error(d) / d[0]))
        if len(pts) >= 3:
            x, y, ex, ey = (np.array(c) for c in zip(*pts))
            fit = line_with_x_errors(x, y, ex, ey)
            if fit is None:
                slope, quality = "no slope: the length spreads no more than its errors | -", "-"
            else:
                b, err, chi2, dof = fit
                slope, quality = f"{b:+.3f} ± {err:.3f} | {interval(b, err, dof)}", f"{chi2 / dof:.2f}"
            out.append(f"| {n} | D/(d^2 gd) against the zero of C_yy | {len(pts)} | {slope} "
                       f"| +1.00 (Kharel & Rognon, D ~ l d gd) | {quality} |")
    out.append("")
    return out


# issue 33's targets: 2% on dv, F, A and Psi, 10% on the length and on D
TARGETS = {"dv_over_gd": 0.02, "F": 0.02, "A": 0.02, "Psi_gd": 0.02, "C_yy_first_zero": 0.10, "D_over_d2gd": 0.10}


def error_budget(groups, k):
    """per (I, N): one record's relative error at its strain, and the strain one seed would need for
    the issue's target if the error falls as strain^-1/2 (the records' own estimator, docs/error-bars.md)"""
    names = [n for n, _, _, _ in OBSERVABLES if n in TARGETS]
    heads = {n: h for n, h, _, _ in OBSERVABLES}
    out = ["### The error budget: does a larger cell self-average?", "",
           "Each cell: the records' mean relative error over their steady window, then (after ->) the strain units "
           "one seed would need for the target (2% on dv, F, A, Psi; 10% on the length and D): the transient plus "
           "(error / target)^2 x the steady window. A cell that self-averages has a relative error that falls as "
           "N^-1/2 at a given strain.", "",
           "| I | N | strain a seed (steady) | " + " | ".join(f"{heads[n]} ({100 * TARGETS[n]:.0f}%)" for n in names)
           + " |", "|" + "---|" * (3 + len(names))]
    for (kk, i, n) in sorted(groups):
        if kk != k:
            continue
        rec = groups[(kk, i, n)]
        strain = float(np.mean([r["result"]["run_length"]["sheared_strain"] for r in rec]))
        start = float(np.mean([r["result"]["steady_state"]["start_strain"] for r in rec]))
        cells = []
        for name in names:
            ve = [value_error(r["result"]["observables"].get(name)) for r in rec]
            rel = [e / abs(v) for v, e in (x for x in ve if x is not None) if v]
            if not rel:
                cells.append("-")
                continue
            rm = float(np.mean(rel))
            cells.append(f"{100 * rm:.2g}% -> {start + (strain - start) * (rm / TARGETS[name]) ** 2:.3g}")
        out.append(f"| {i:g} | {n} | {strain:.1f} ({strain - start:.1f}) | " + " | ".join(cells) + " |")
    out.append("")
    return out


def main(paths):
    groups = load(paths)
    lines = ["# The size study (issue 33), summarised", "",
             f"`tools/size_study_summary.py {' '.join(paths)}`", "",
             "Each cell: the seeds' mean ± its error from the records' errors, the seeds' scatter over sqrt(n) in "
             "brackets (two seeds or more). `zero of C_yy` is the first zero of the transverse velocity's correlation "
             "along the flow (docs/model.md section 16), the length read against Kharel & Rognon's vortex size; "
             "the vortex size by C_yy's lowest point sits at the half-width in most records (a bound) and is left out.",
             ""]
    for k in sorted({kk for kk, _, _ in groups}):
        lines.append(f"## K = {k:g}")
        lines.append("")
        for i in sorted({ii for kk, ii, _ in groups if kk == k}):
            table, ns = against_n(groups, k, i)
            lines += table
            lines += limit_lines(groups, k, i, ns)
        lines += exponents(groups, k)
        lines += error_budget(groups, k)
    print("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
