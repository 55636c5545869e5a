#include "grainflow/measure/spectral_peak.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace grainflow {

std::vector<double> cosine_spectrum(const std::vector<double>& c, double dt, const std::vector<double>& omega) {
  const std::size_t n = c.size();
  std::vector<double> tapered(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double w = std::cos(std::numbers::pi * static_cast<double>(k) / (2.0 * static_cast<double>(n)));
    tapered[k] = c[k] * w * w;
  }
  std::vector<double> s(omega.size(), 0.0);
  for (std::size_t i = 0; i < omega.size(); ++i) {
    // cos(omega k dt) by the rotation recurrence: one sin and cos an omega, not n (its drift
    // over 800 lags is about 800 epsilon)
    const double c1 = std::cos(omega[i] * dt), s1 = std::sin(omega[i] * dt);
    double ck = 1.0, sk = 0.0, sum = 0.0;
    for (std::size_t k = 1; k < n; ++k) {
      const double next = ck * c1 - sk * s1;
      sk = sk * c1 + ck * s1;
      ck = next;
      sum += tapered[k] * ck;
    }
    s[i] = dt * (tapered.empty() ? 0.0 : tapered[0] + 2.0 * sum);
  }
  return s;
}

namespace {

struct Grid {
  std::vector<double> omega, s;
};

Grid spectrum_between(const std::vector<double>& c, double dt, double omega_lo, double omega_hi) {
  const double step = 2.0 * std::numbers::pi / (static_cast<double>(c.size()) * dt) / 4.0;
  Grid g;
  for (double w = omega_lo; w <= omega_hi + 0.5 * step; w += step) g.omega.push_back(w);
  g.s = cosine_spectrum(c, dt, g.omega);
  return g;
}

// S above the straight baseline between S at grid points lo and hi (the band's edges)
struct Excess {
  const Grid& g;
  std::size_t lo, hi;
  double operator()(std::size_t i) const {
    const double w_lo = g.omega[lo], w_hi = g.omega[hi];
    return g.s[i] - (g.s[lo] + (g.s[hi] - g.s[lo]) * (g.omega[i] - w_lo) / (w_hi - w_lo));
  }
};

// The peak at m inside the band [lo, hi] (lo < m < hi), its share of c_0 read as a Lorentzian's:
// S - baseline = H / (1 + ((omega - omega_0) / gamma)^2) holds (1/pi) int = H gamma, the ring
// a e^{-t/tau_r} cos(omega_0 t) having H = a tau_r and gamma = 1/tau_r. H is read at the maximum
// and gamma as the mean half width at half H of the two sides (the excess is 0 at both band
// edges, so both reach it). A ring is a Lorentzian only while it dies out inside the taper:
// beside a decay as psi's (a e^{-t/5} + ring, a = 0.2-0.6, period 10.9, window n dt = 160) it reads
// 0.41-0.71 of the ring's weight for tau_r = n dt / 16, 0.77-0.91 for n dt / 8, 0.99-1.06 for
// n dt / 4, 1.18-1.22 for n dt / 2, and up to pi/2 for a ring that does not decay, which takes the
// taper's shape (test SpectralPeak.TheWeightIsALorentziansForRingsShorterThanTheWindow holds
// a = 0.4's 0.865, 1.039, 1.204 and 1.633 at n dt / 8, / 4, / 2 and undecayed). The
// rings measured live 15-40 t_i against windows of 70-157 t_i (docs/model.md section 16).
SpectralPeak peak_in_band(const Grid& g, std::size_t lo, std::size_t hi, std::size_t m) {
  const Excess excess{g, lo, hi};
  const double h = excess(m);
  double width = 0.0;
  for (std::size_t i = m; i > lo; --i)  // below the peak
    if (excess(i - 1) <= 0.5 * h) {
      const double f = (excess(i) - 0.5 * h) / (excess(i) - excess(i - 1));
      width += g.omega[m] - (g.omega[i] - f * (g.omega[i] - g.omega[i - 1]));
      break;
    }
  for (std::size_t i = m; i < hi; ++i)  // above it
    if (excess(i + 1) <= 0.5 * h) {
      const double f = (excess(i) - 0.5 * h) / (excess(i) - excess(i + 1));
      width += (g.omega[i] + f * (g.omega[i + 1] - g.omega[i])) - g.omega[m];
      break;
    }
  // the maximum of the excess between grid points, the parabola through m - 1, m, m + 1 (on the
  // excess, so that the decay's slope under the peak does not move it; the grid's step is 1.7%
  // of the period at 4x10^4 grains' ring, 7% at 1.6x10^5 grains')
  const double a = excess(m - 1), c = excess(m + 1), curvature = a - 2.0 * h + c;
  const double shift = curvature < 0.0 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
  SpectralPeak p;
  p.found = true;
  p.period = 2.0 * std::numbers::pi / (g.omega[m] + shift * (g.omega[m + 1] - g.omega[m]));
  p.weight = h > 0.0 ? h * 0.5 * width : 0.0;
  p.half_width = 0.5 * width;
  p.band_low_period = 2.0 * std::numbers::pi / g.omega[hi];
  p.band_high_period = 2.0 * std::numbers::pi / g.omega[lo];
  return p;
}

bool interior_maximum(const Grid& g, std::size_t i) {
  return i > 0 && i + 1 < g.s.size() && g.s[i] > g.s[i - 1] && g.s[i] >= g.s[i + 1];
}

}  // namespace

std::vector<SpectralPeak> oscillations(const std::vector<double>& c, double dt, double min_period, double max_period) {
  std::vector<SpectralPeak> peaks;
  if (c.size() < 4 || !(dt > 0.0) || !(min_period > 0.0) || !(max_period > min_period)) return peaks;
  const Grid g = spectrum_between(c, dt, 2.0 * std::numbers::pi / max_period, 2.0 * std::numbers::pi / min_period);
  for (std::size_t m = 0; m < g.s.size(); ++m) {
    if (!interior_maximum(g, m)) continue;
    // the band: to the nearest minimum of S on either side, and no wider on one side than on
    // the other. Above a ring S often falls to the end of the search without a minimum; a
    // baseline drawn to there sat above the decay under the peak and read the weight of a ring
    // lasting n dt / 8 as 0.61-0.86 of it, against 0.77-0.91 with the band made symmetric.
    std::size_t lo = m, hi = m;
    while (lo > 0 && g.s[lo - 1] <= g.s[lo]) --lo;
    while (hi + 1 < g.s.size() && g.s[hi + 1] <= g.s[hi]) ++hi;
    const std::size_t half = std::min(m - lo, hi - m);
    SpectralPeak p = peak_in_band(g, m - half, m + half, m);
    // clipped: the side that set the width ended at the search's end, S still falling there
    p.band_clipped = (half == m - lo && lo == 0) || (half == hi - m && hi + 1 == g.s.size());
    peaks.push_back(p);
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](const SpectralPeak& a, const SpectralPeak& b) { return a.weight > b.weight; });
  return peaks;
}

SpectralPeak strongest_oscillation(const std::vector<double>& c, double dt, double min_period, double max_period) {
  const std::vector<SpectralPeak> peaks = oscillations(c, dt, min_period, max_period);
  return peaks.empty() ? SpectralPeak{} : peaks.front();
}

double summed_weight(const std::vector<SpectralPeak>& peaks) {
  double sum = 0.0;
  for (const SpectralPeak& p : peaks) sum += p.weight;
  return sum;
}

SpectralPeak oscillation_near(const std::vector<double>& c, double dt, const SpectralPeak& near) {
  if (!near.found || c.size() < 4 || !(dt > 0.0)) return {};
  const double two_pi = 2.0 * std::numbers::pi;
  const Grid g = spectrum_between(c, dt, two_pi / near.band_high_period, two_pi / near.band_low_period);
  // the highest local maximum of S inside the reference band (the nearest to the reference's
  // period could be a wiggle of the noise beside it)
  std::size_t pick = g.s.size();
  for (std::size_t i = 0; i < g.s.size(); ++i)
    if (interior_maximum(g, i) && (pick == g.s.size() || g.s[i] > g.s[pick])) pick = i;
  if (pick == g.s.size()) return {};
  SpectralPeak out = peak_in_band(g, 0, g.s.size() - 1, pick);  // the reference band: replicates read the same thing
  out.band_clipped = near.band_clipped;
  return out;
}

}  // namespace grainflow
