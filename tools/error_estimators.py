#!/usr/bin/env python3
"""Three estimators of the standard error of a correlated mean on synthetic series with known
answers (docs/error-bars.md): Flyvbjerg-Petersen blocking with at least 8 blocks (grainflow's
estimator until 2026-12), Wolff's automatic window (2004, S = 1.5) and Geyer's initial monotone
sequence (1992), the last two with the mean-subtraction bias correction (Wolff eq. 49). Geyer's
is what measure/mean_error.cpp implements.

For each case it prints <reported stderr^2> / true variance of the mean (1 = right) and the
standard deviation of (mean - truth) / stderr (1 = right; above 1 partly from the t tails of a
few independent samples).   /usr/bin/python3 tools/error_estimators.py [realisations]
"""
import math
import sys

import numpy as np

rng = np.random.default_rng(1)


def autocovariance(x):
    n = len(x)
    y = x - x.mean()
    f = np.fft.rfft(y, 2 * n)
    return np.fft.irfft(f * np.conj(f))[:n] / np.arange(n, 0, -1)


def blocking(x):
    levels, s = [], np.array(x)
    while len(s) >= 8:
        n = len(s)
        se = math.sqrt(s.var(ddof=1) / n)
        levels.append((se, se / math.sqrt(2 * (n - 1))))
        m = len(s) // 2
        s = 0.5 * (s[0:2 * m:2] + s[1:2 * m:2])
    for l in range(len(levels)):
        if all(levels[m][0] - levels[m][1] <= levels[l][0] for m in range(l + 1, len(levels))):
            return levels[l][0]
    return levels[-1][0]


def wolff(x, S=1.5):
    n = len(x)
    g = autocovariance(x)
    cs = np.cumsum(g[1:n // 2 + 1]) / g[0]
    W = n // 2
    for w in range(1, n // 2 + 1):
        ti = 0.5 + cs[w - 1]
        tau = S / math.log((2 * ti + 1) / (2 * ti - 1)) if ti > 0.5 else 1e-9
        if math.exp(-w / tau) - tau / math.sqrt(w * n) < 0:
            W = w
            break
    C = g[0] + 2 * np.sum(g[1:W + 1])
    return math.sqrt(max(C, 1e-300) * (1 + (2 * W + 1) / n) / n)


def geyer(x):
    n = len(x)
    g = autocovariance(x)
    pairs, k = [], 0
    while 2 * k + 1 <= n // 2:
        G = g[2 * k] + g[2 * k + 1]
        if G <= 0:
            break
        pairs.append(min(G, pairs[-1]) if pairs else G)
        k += 1
    W = 2 * len(pairs) - 1 if pairs else 0
    C = max(-g[0] + 2 * sum(pairs), g[0])
    return math.sqrt(C * (1 + (2 * W + 1) / n) / n)


def ar1(n, tau, reps):
    a = math.exp(-1 / tau)
    x = np.zeros((reps, n))
    x[:, 0] = rng.standard_normal(reps)
    e = rng.standard_normal((reps, n)) * math.sqrt(1 - a * a)
    for t in range(1, n):
        x[:, t] = a * x[:, t - 1] + e[:, t]
    return x


def ar1_variance_of_mean(n, tau):
    a = math.exp(-1 / tau)
    k = np.arange(1, n)
    return (1 + 2 * np.sum((1 - k / n) * a ** k)) / n


def main():
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 600
    estimators = {"blocking": blocking, "wolff": wolff, "geyer": geyer}
    print("| case | n | " + " | ".join(f"{k}: var ratio, sd(z)" for k in estimators) + " |")
    print("|---|---|" + "---|" * len(estimators))
    for n in (300, 2000):
        cases = []
        for tau in (1, 5, n / 20):
            cases.append((f"AR(1), tau = {tau:g}", ar1(n, tau, reps), ar1_variance_of_mean(n, tau)))
        for slow, amp in ((40, 0.3), (n / 40, 0.7)):
            x = ar1(n, 2, reps) + amp * ar1(n, slow, reps)
            cases.append((f"AR(1) tau 2 + {amp} x AR(1) tau {slow:g}", x,
                          ar1_variance_of_mean(n, 2) + amp ** 2 * ar1_variance_of_mean(n, slow)))
        phase = rng.uniform(0, 2 * np.pi, reps)
        x = rng.standard_normal((reps, n)) + 0.5 * np.sin(2 * np.pi * 0.7 * np.arange(n) / n + phase[:, None])
        cases.append(("noise + 0.5 sin(period 1.4 n)", x, np.mean(x.mean(axis=1) ** 2)))
        for name, x, truth in cases:
            cells = []
            for f in estimators.values():
                se = np.array([f(row) for row in x])
                cells.append(f"{np.mean(se ** 2) / truth:.2f}, {np.std(x.mean(axis=1) / se):.2f}")
            print(f"| {name} | {n} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
