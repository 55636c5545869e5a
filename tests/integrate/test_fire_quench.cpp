// FIRE's velocity update (Bitzek et al., PRL 97, 170201, 2006): downhill it turns the velocity
// toward the force keeping the mixture (1 - alpha) v + alpha |v| F/|F|, and lowers alpha only
// after n_min downhill steps; uphill it stops every grain and starts alpha again; the same bits
// on any thread count.
#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/integrate/fire_quench.hpp"

using namespace grainflow;

namespace {
Particles grains_with(std::size_t n) {
  Particles p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.set_disk(i, 0.5, 1.0);
    const double a = 0.37 * static_cast<double>(i);
    p.vx[i] = std::cos(a);
    p.vy[i] = 0.5 * std::sin(1.3 * a);
    p.omega[i] = 0.1 * std::cos(2.1 * a);
    p.fx[i] = std::cos(a + 0.4) + 0.2;  // mostly along v: the power is positive
    p.fy[i] = 0.5 * std::sin(1.3 * a + 0.4);
    p.torque[i] = 0.05;
  }
  return p;
}
double norm(const std::vector<double>& x, const std::vector<double>& y) {
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) s += x[i] * x[i] + y[i] * y[i];
  return std::sqrt(s);
}
}  // namespace

TEST(FireQuench, DownhillTheVelocityTurnsTowardTheForceByAlpha) {
  Particles p = grains_with(7);
  const Particles before = p;
  FireQuench fire;
  EXPECT_FALSE(fire.update(p, 1));
  const double v = norm(before.vx, before.vy), f = norm(before.fx, before.fy), alpha = 0.1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p.vx[i], (1 - alpha) * before.vx[i] + alpha * v * before.fx[i] / f, 1e-14);
    EXPECT_NEAR(p.vy[i], (1 - alpha) * before.vy[i] + alpha * v * before.fy[i] / f, 1e-14);
    EXPECT_EQ(p.omega[i], before.omega[i]);  // the mixing is translational; the power counts the spin
  }
  EXPECT_EQ(fire.resets(), 0);
}

TEST(FireQuench, AVelocityAlongTheForceIsKept) {
  Particles p = grains_with(5);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = 2.0 * p.fx[i];
    p.vy[i] = 2.0 * p.fy[i];
  }
  const Particles before = p;
  FireQuench fire;
  fire.update(p, 1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p.vx[i], before.vx[i], 1e-13);
    EXPECT_NEAR(p.vy[i], before.vy[i], 1e-13);
  }
}

TEST(FireQuench, AlphaFallsOnlyAfterNMinDownhillStepsAndAnUphillStepStopsEveryGrain) {
  Particles p = grains_with(6);
  FireQuench fire;
  for (int k = 0; k < 5; ++k) {
    fire.update(p, 1);
    EXPECT_EQ(fire.alpha(), 0.1) << "step " << k;
  }
  fire.update(p, 1);
  EXPECT_DOUBLE_EQ(fire.alpha(), 0.1 * 0.99);
  // turn the forces against the motion: P < 0
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.fx[i] = -p.vx[i];
    p.fy[i] = -p.vy[i];
    p.torque[i] = -p.omega[i];
  }
  EXPECT_TRUE(fire.update(p, 1));
  EXPECT_EQ(fire.resets(), 1);
  EXPECT_EQ(fire.alpha(), 0.1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.vx[i], 0.0);
    EXPECT_EQ(p.vy[i], 0.0);
    EXPECT_EQ(p.omega[i], 0.0);
  }
}

TEST(FireQuench, ASpinAgainstItsTorqueCountsInThePower) {
  // translation exactly at zero power, the spins against their torques: uphill
  Particles p = grains_with(4);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.fx[i] = -p.vy[i];
    p.fy[i] = p.vx[i];
    p.torque[i] = -p.omega[i];
  }
  FireQuench fire;
  EXPECT_TRUE(fire.update(p, 1));
}

TEST(FireQuench, TheUpdateIsBitwiseTheSameOnOneAndTwoThreads) {
  Particles a = grains_with(5000), b = a;  // ten chunks
  FireQuench fa, fb;
  for (int k = 0; k < 3; ++k) {
    fa.update(a, 1);
    fb.update(b, 2);
  }
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
}
