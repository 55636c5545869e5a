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
    // cos(omega k dt) by the rotation recurrence: one sin and cos an omega, not n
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

// The peak at m's share of c_0, as a Lorentzian's: S - baseline = H / (1 + ((omega - omega_0) /
// gamma)^2) holds (1/pi) int = H gamma, the ringing a e^{-t/tau} cos(omega_0 t) having H = a tau and
// gamma = 1/tau. H is read at m and gamma as the half width at half H on either side (the mean
// of the sides that reach it inside the band [lo, hi]), the baseline straight between S(lo)
// and S(hi). It reads 0.619, 0.394, 0.179 and 0.077 for rings of 0.6, 0.4, 0.2 and 0.1 beside a
// decay as psi's (the baseline sits above the decay's convex tail, so a weak ring reads low);
// integrating S - baseline over the band instead cut the Lorentzian's tails: 0.29 for 0.4, 0.05
// for 0.1 (test SpectralPeak.FindsARingingsPeriodAndItsShare).
double lorentzian_weight(const Grid& g, std::size_t lo, std::size_t hi, std::size_t m) {
  const double w_lo = g.omega[lo], w_hi = g.omega[hi], s_lo = g.s[lo], s_hi = g.s[hi];
  auto excess = [&](std::size_t i) {
    return hi == lo ? 0.0 : g.s[i] - (s_lo + (s_hi - s_lo) * (g.omega[i] - w_lo) / (w_hi - w_lo));
  };
  const double h = excess(m);
  if (!(h > 0.0)) return 0.0;
  double widths = 0.0;
  int sides = 0;
  for (std::size_t i = m; i > lo; --i)  // below the peak
    if (excess(i - 1) <= 0.5 * h) {
      const double f = (excess(i) - 0.5 * h) / (excess(i) - excess(i - 1));
      widths += g.omega[m] - (g.omega[i] - f * (g.omega[i] - g.omega[i - 1]));
      ++sides;
      break;
    }
  for (std::size_t i = m; i < hi; ++i)  // above it
    if (excess(i + 1) <= 0.5 * h) {
      const double f = (excess(i) - 0.5 * h) / (excess(i) - excess(i + 1));
      widths += (g.omega[i] + f * (g.omega[i + 1] - g.omega[i])) - g.omega[m];
      ++sides;
      break;
    }
  const double gamma = sides > 0 ? widths / sides : 0.5 * (w_hi - w_lo);
  return h * gamma;
}

// the maximum's frequency between grid points: the parabola through S at m - 1, m, m + 1 (the
// grid's step is 1.7% of the period at psi's 4x10^4-grain ringing; all seeds read the same point)
double refined_omega(const Grid& g, std::size_t m) {
  const double a = g.s[m - 1], b = g.s[m], c = g.s[m + 1], curvature = a - 2.0 * b + c;
  const double shift = curvature < 0.0 ? 0.5 * (a - c) / curvature : 0.0;
  return g.omega[m] + shift * (g.omega[m + 1] - g.omega[m]);
}

// the peak at grid point m, its band between the nearest minima either side
SpectralPeak peak_at(const Grid& g, std::size_t m) {
  std::size_t lo = m, hi = m;
  while (lo > 0 && g.s[lo - 1] <= g.s[lo]) --lo;
  while (hi + 1 < g.s.size() && g.s[hi + 1] <= g.s[hi]) ++hi;
  SpectralPeak p;
  p.found = true;
  p.period = 2.0 * std::numbers::pi / refined_omega(g, m);
  p.weight = lorentzian_weight(g, lo, hi, m);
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
  for (std::size_t i = 0; i < g.s.size(); ++i)
    if (interior_maximum(g, i)) peaks.push_back(peak_at(g, i));
  std::stable_sort(peaks.begin(), peaks.end(), [](const SpectralPeak& a, const SpectralPeak& b) { return a.weight > b.weight; });
  return peaks;
}

SpectralPeak strongest_oscillation(const std::vector<double>& c, double dt, double min_period, double max_period) {
  const std::vector<SpectralPeak> peaks = oscillations(c, dt, min_period, max_period);
  return peaks.empty() ? SpectralPeak{} : peaks.front();
}

SpectralPeak oscillation_near(const std::vector<double>& c, double dt, const SpectralPeak& near) {
  SpectralPeak out;
  if (!near.found || c.size() < 4) return out;
  const double two_pi = 2.0 * std::numbers::pi;
  const Grid g = spectrum_between(c, dt, two_pi / near.band_high_period, two_pi / near.band_low_period);
  const double target = two_pi / near.period;
  std::size_t pick = g.s.size();
  for (std::size_t i = 0; i < g.s.size(); ++i)
    if (interior_maximum(g, i) && (pick == g.s.size() || std::abs(g.omega[i] - target) < std::abs(g.omega[pick] - target)))
      pick = i;
  if (pick == g.s.size()) return out;
  out.found = true;
  out.period = two_pi / refined_omega(g, pick);
  out.weight = lorentzian_weight(g, 0, g.s.size() - 1, pick);  // the reference band: replicates read the same thing
  out.band_low_period = near.band_low_period;
  out.band_high_period = near.band_high_period;
  return out;
}

}  // namespace grainflow
