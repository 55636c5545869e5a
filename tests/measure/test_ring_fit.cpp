// Damped rings fitted in time: exact curves give back their rings and decay, two rings are read
// apart, and a replicate fitted again from the whole follows its own curve.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grainflow/measure/ring_fit.hpp"

using namespace grainflow;

namespace {
constexpr double kPi = std::numbers::pi;

// b1 e^{-t/s1} + b2 e^{-t/s2} + sum of rings, at lags k dt
std::vector<double> curve(double b1, double s1, double b2, double s2, const std::vector<Ring>& rings, double dt,
                          std::size_t n) {
  std::vector<double> c(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    c[k] = b1 * std::exp(-t / s1) + b2 * std::exp(-t / s2);
    for (const Ring& r : rings) {
      const double w = 2.0 * kPi / r.period;
      c[k] += std::exp(-t / r.lifetime) * (r.weight * std::cos(w * t) + r.sine * std::sin(w * t));
    }
  }
  return c;
}

Ring ring(double weight, double sine, double period, double lifetime) {
  Ring r;
  r.weight = weight, r.sine = sine, r.period = period, r.lifetime = lifetime;
  return r;
}
}  // namespace

TEST(RingFit, AnExactCurveGivesBackItsRingAndDecay) {
  // psi's make-up at (0.001, 1e-3), 4x10^4 grains: a fast and a slow decay and a ring of 0.14
  const double dt = 0.2777;
  const Ring truth = ring(0.14, -0.066, 10.35, 22.0);
  const std::vector<double> c = curve(0.35, 3.4, 0.44, 68.0, {truth}, dt, 801);
  const RingFit f = fit_rings(c, dt, {ring(0.0, 0.0, 10.5, 40.0)}, 105.0);  // a guess off by 1.5% and 2x
  ASSERT_TRUE(f.converged);
  ASSERT_EQ(f.rings.size(), 1u);
  EXPECT_EQ(f.lags, 379u);  // lags 0 .. 105 / dt
  EXPECT_NEAR(f.rings[0].weight, 0.14, 1e-6);
  EXPECT_NEAR(f.rings[0].sine, -0.066, 1e-6);
  EXPECT_NEAR(f.rings[0].period, 10.35, 1e-5);
  EXPECT_NEAR(f.rings[0].lifetime, 22.0, 1e-4);
  EXPECT_NEAR(f.rings[0].quality(), kPi * 22.0 / 10.35, 1e-4);
  EXPECT_LT(f.rms, 1e-8);
  // the two decays, in either order
  const bool fast_first = f.decay[1] < f.decay[3];
  EXPECT_NEAR(f.decay[fast_first ? 1 : 3], 3.4, 1e-4);
  EXPECT_NEAR(f.decay[fast_first ? 3 : 1], 68.0, 1e-3);
  EXPECT_NEAR(f.decay[fast_first ? 0 : 2], 0.35, 1e-6);
}

TEST(RingFit, TwoRingsAreReadApart) {
  // the cell's lowest shear wave and the wave of half its length
  const double dt = 0.2;
  const std::vector<double> c =
      curve(0.4, 1.0, 0.25, 12.0, {ring(0.25, 0.0, 21.0, 30.0), ring(0.06, 0.01, 10.6, 15.0)}, dt, 801);
  const RingFit f = fit_rings(c, dt, {ring(0.0, 0.0, 20.0, 20.0), ring(0.0, 0.0, 11.0, 20.0)}, 160.0);
  ASSERT_TRUE(f.converged);
  ASSERT_EQ(f.rings.size(), 2u);
  EXPECT_NEAR(f.rings[0].weight, 0.25, 1e-5);
  EXPECT_NEAR(f.rings[0].period, 21.0, 1e-4);
  EXPECT_NEAR(f.rings[1].weight, 0.06, 1e-5);
  EXPECT_NEAR(f.rings[1].period, 10.6, 1e-4);
  EXPECT_NEAR(f.rings[1].lifetime, 15.0, 1e-3);
}

TEST(RingFit, ARefitFollowsItsOwnCurve) {
  // a replicate whose ring is 10% stronger and 5% longer-lived, fitted from the whole's solution
  const double dt = 0.2;
  const std::vector<double> whole = curve(0.3, 2.0, 0.3, 20.0, {ring(0.4, 0.0, 10.9, 30.0)}, dt, 801);
  const std::vector<double> other = curve(0.3, 2.0, 0.26, 20.0, {ring(0.44, 0.0, 10.9, 31.5)}, dt, 801);
  const RingFit f = fit_rings(whole, dt, {ring(0.0, 0.0, 10.9, 20.0)}, 109.0);
  const RingFit g = refit_rings(other, dt, f);
  ASSERT_TRUE(g.converged);
  EXPECT_EQ(g.lags, f.lags);
  EXPECT_NEAR(g.rings[0].weight, 0.44, 1e-5);
  EXPECT_NEAR(g.rings[0].lifetime, 31.5, 1e-3);
  // too few lags for the model: no fit
  EXPECT_FALSE(fit_rings(std::vector<double>(10, 1.0), dt, {ring(0.0, 0.0, 10.9, 20.0)}, 109.0).converged);
}
