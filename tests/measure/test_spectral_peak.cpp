// The strongest oscillation of a correlation function: its period and its share of the variance
// on curves of known make-up, and S's integral is c(0) whatever c is.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>
#include <utility>

#include "grainflow/measure/spectral_peak.hpp"

using namespace grainflow;

namespace {
constexpr double kPi = std::numbers::pi;

// (1 - a) e^{-t/tau} + a e^{-t/tau_r} cos(2 pi t / period), at lags k dt
std::vector<double> decay_and_ringing(double a, double tau, double period, double tau_r, double dt, std::size_t n) {
  std::vector<double> c(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    c[k] = (1.0 - a) * std::exp(-t / tau) + a * std::exp(-t / tau_r) * std::cos(2.0 * kPi * t / period);
  }
  return c;
}
}  // namespace

TEST(SpectralPeak, TheSpectrumIntegratesToTheVarianceAtLagZero) {
  const double dt = 0.2;
  const std::vector<double> c = decay_and_ringing(0.4, 5.0, 10.9, 40.0, dt, 801);
  std::vector<double> omega;
  const std::size_t points = 20000;
  for (std::size_t i = 0; i <= points; ++i)
    omega.push_back(kPi / dt * static_cast<double>(i) / static_cast<double>(points));
  const std::vector<double> s = cosine_spectrum(c, dt, omega);
  double integral = 0.0;
  for (std::size_t i = 0; i < points; ++i) integral += 0.5 * (s[i] + s[i + 1]) * (omega[i + 1] - omega[i]);
  EXPECT_NEAR(integral / kPi, c[0], 1e-6);
}

TEST(SpectralPeak, FindsARingingsPeriodAndItsShare) {
  // the shape of psi at 4x10^4 grains, I = 0.002 (period 10.9 t_i), and weaker ones: the
  // base under the peak sits on the decay's slope, so a weak ring reads low (0.76 of 0.1)
  for (auto [a, tolerance] : {std::pair{0.6, 0.1}, std::pair{0.4, 0.1}, std::pair{0.2, 0.2}, std::pair{0.1, 0.3}}) {
    const double dt = 0.2;
    const std::vector<double> c = decay_and_ringing(a, 5.0, 10.9, 40.0, dt, 801);
    const SpectralPeak p = strongest_oscillation(c, dt, 4 * dt, 80.0);
    ASSERT_TRUE(p.found) << a;
    EXPECT_NEAR(p.period, 10.9, 0.02 * 10.9) << a;
    EXPECT_NEAR(p.weight, a, tolerance * a) << a;
    EXPECT_LT(p.band_low_period, 10.9);
    EXPECT_GT(p.band_high_period, 10.9);
    // the half width is the ring's 1 / lifetime, widened by the taper's resolution (2 pi / 160)
    EXPECT_GT(p.half_width, 1.0 / 40.0) << a;
    EXPECT_LT(p.half_width, 1.0 / 40.0 + 2.0 * kPi / 160.0) << a;
  }
}

TEST(SpectralPeak, APlainDecayHasNoPeak) {
  const double dt = 0.2;
  EXPECT_FALSE(strongest_oscillation(decay_and_ringing(0.0, 5.0, 10.9, 40.0, dt, 801), dt, 4 * dt, 80.0).found);
  // nor two decays
  std::vector<double> c(801);
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    c[k] = 0.5 * std::exp(-0.2 * t) + 0.5 * std::exp(-0.02 * t);
  }
  EXPECT_FALSE(strongest_oscillation(c, dt, 4 * dt, 80.0).found);
}

TEST(SpectralPeak, TwoRingsAreTwoPeaksTheStrongerFirst) {
  // the cell's first two shear waves, as 1.6x10^5 grains' psi at I = 0.01 held them (21 and 10.6 t_i)
  const double dt = 0.0875;
  std::vector<double> c(801);
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    c[k] = 0.7 * std::exp(-t / 3.0) + 0.2 * std::exp(-t / 30.0) * std::cos(2.0 * kPi * t / 21.0) +
           0.1 * std::exp(-t / 30.0) * std::cos(2.0 * kPi * t / 10.6);
  }
  const std::vector<SpectralPeak> peaks = oscillations(c, dt, 4 * dt, 35.0);
  ASSERT_GE(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].period, 21.0, 0.03 * 21.0);
  EXPECT_NEAR(peaks[1].period, 10.6, 0.03 * 10.6);
  // beside the decay the prominence's base sits on its slope, so both read low (0.117 for 0.2,
  // 0.051 for 0.1): a ranking and a start for the fit in time, not a reading
  EXPECT_GT(peaks[0].weight, 0.4 * 0.2);
  EXPECT_LT(peaks[0].weight, 1.2 * 0.2);
  EXPECT_GT(peaks[1].weight, 0.4 * 0.1);
  EXPECT_LT(peaks[1].weight, 1.2 * 0.1);
  for (std::size_t k = 2; k < peaks.size(); ++k) EXPECT_LT(peaks[k].weight, 0.01);  // nothing else rings
}

TEST(SpectralPeak, TheWeightIsALorentziansForRingsShorterThanTheWindow) {
  // the window is n dt = 160; a ring of 0.4 lasting tau_r beside psi's decay
  const double dt = 0.2, a = 0.4;
  // {tau_r, lowest and highest reading of a}: a Lorentzian's area is exact for a ring dying out inside the taper
  // (measured 0.760, 0.981, 1.171, 1.632)
  for (auto [tau_r, low, high] : {std::tuple{20.0, 0.70, 0.82}, std::tuple{40.0, 0.92, 1.04},
                                  std::tuple{80.0, 1.1, 1.25}, std::tuple{1e6, 1.55, 1.7}}) {
    const SpectralPeak p = strongest_oscillation(decay_and_ringing(a, 5.0, 10.9, tau_r, dt, 801), dt, 4 * dt, 80.0);
    ASSERT_TRUE(p.found) << tau_r;
    EXPECT_GT(p.weight / a, low) << tau_r;
    EXPECT_LT(p.weight / a, high) << tau_r;
    EXPECT_NEAR(p.period, 10.9, 0.005 * 10.9) << tau_r;  // the period holds whatever the shape
  }
}

TEST(SpectralPeak, ABandAtTheEndOfThePeriodsSearchedIsSaidToBeClipped) {
  const double dt = 0.2;
  const std::vector<double> c = decay_and_ringing(0.4, 5.0, 10.9, 40.0, dt, 801);
  EXPECT_FALSE(strongest_oscillation(c, dt, 4 * dt, 80.0).band_clipped);
  // searched only up to 12 t_i: the band's long-period edge is the search's
  const SpectralPeak p = strongest_oscillation(c, dt, 4 * dt, 12.0);
  ASSERT_TRUE(p.found);
  EXPECT_TRUE(p.band_clipped);
}
