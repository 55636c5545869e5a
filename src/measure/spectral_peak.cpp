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

// where S crosses `level` between grid points i and j (S above it at i, not above at j)
double crossing(const Grid& g, std::size_t i, std::size_t j, double level) {
  const double f = (g.s[i] - level) / (g.s[i] - g.s[j]);
  return g.omega[i] + f * (g.omega[j] - g.omega[i]);
}

// The peak at the local maximum m read by its prominence: the lowest point of S on each side
// before S rises above S_m or the search ends, the higher of the two the base; the height above
// the base times the half width at half that height is a Lorentzian's area. A flat base at the
// higher minimum, not a line to the nearer one: two resolved rings side by side dip between
// them, and a band closed at the dip read each as a fraction of itself (psi at (0.001, 1e-3),
// 4x10^4 grains: 0.019 of a ring the fit in time reads as 0.141, measure/ring_fit.hpp).
SpectralPeak prominent_peak(const Grid& g, std::size_t m) {
  const std::size_t n = g.s.size();
  std::size_t low_left = m, low_right = m, end_left = m, end_right = m;
  for (std::size_t i = m; i-- > 0 && g.s[i] <= g.s[m]; end_left = i)
    if (g.s[i] < g.s[low_left]) low_left = i;
  for (std::size_t i = m + 1; i < n && g.s[i] <= g.s[m]; end_right = i, ++i)
    if (g.s[i] < g.s[low_right]) low_right = i;
  const bool left_sets = g.s[low_left] >= g.s[low_right];
  const double base = left_sets ? g.s[low_left] : g.s[low_right], height = g.s[m] - base;
  SpectralPeak p;
  if (!(height > 0.0)) return p;
  // the half width at half height, each side's crossing interpolated; both sides reach it, since
  // each side's minimum is at or below the base
  const double half = base + 0.5 * height;
  std::size_t lo = m, hi = m;
  while (lo > 0 && g.s[lo - 1] > half) --lo;
  while (hi + 1 < n && g.s[hi + 1] > half) ++hi;
  const double w_lo = lo > 0 ? crossing(g, lo, lo - 1, half) : g.omega[0];
  const double w_hi = hi + 1 < n ? crossing(g, hi, hi + 1, half) : g.omega[n - 1];
  // the maximum between grid points, the parabola through m - 1, m, m + 1 (the grid's step is
  // 1.7% of the period at 4x10^4 grains' ring, 7% at 1.6x10^5 grains')
  const double a = g.s[m - 1], c = g.s[m + 1], curvature = a - 2.0 * g.s[m] + c;
  const double shift = curvature < 0.0 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
  p.found = true;
  p.period = 2.0 * std::numbers::pi / (g.omega[m] + shift * (g.omega[m + 1] - g.omega[m]));
  p.half_width = 0.5 * (w_hi - w_lo);
  p.weight = height * p.half_width;
  p.band_low_period = 2.0 * std::numbers::pi / g.omega[end_right];
  p.band_high_period = 2.0 * std::numbers::pi / g.omega[end_left];
  // clipped: the side that set the base ran to the search's end, S still falling there
  p.band_clipped = left_sets ? low_left == 0 : low_right == n - 1;
  return p;
}

}  // namespace

std::vector<SpectralPeak> oscillations(const std::vector<double>& c, double dt, double min_period, double max_period) {
  std::vector<SpectralPeak> peaks;
  if (c.size() < 4 || !(dt > 0.0) || !(min_period > 0.0) || !(max_period > min_period)) return peaks;
  const Grid g = spectrum_between(c, dt, 2.0 * std::numbers::pi / max_period, 2.0 * std::numbers::pi / min_period);
  for (std::size_t m = 1; m + 1 < g.s.size(); ++m) {
    if (!(g.s[m] > g.s[m - 1] && g.s[m] >= g.s[m + 1])) continue;
    const SpectralPeak p = prominent_peak(g, m);
    if (p.found) peaks.push_back(p);
  }
  std::stable_sort(peaks.begin(), peaks.end(),
                   [](const SpectralPeak& a, const SpectralPeak& b) { return a.weight > b.weight; });
  return peaks;
}

SpectralPeak strongest_oscillation(const std::vector<double>& c, double dt, double min_period, double max_period) {
  const std::vector<SpectralPeak> peaks = oscillations(c, dt, min_period, max_period);
  return peaks.empty() ? SpectralPeak{} : peaks.front();
}

}  // namespace grainflow
