#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/contact/contact_force.hpp"

using namespace grainflow;

namespace {
ContactLaw law_with(double mu) {
  ContactLaw l;
  l.kn = 1000.0;
  l.kt = 500.0;
  l.mu = mu;
  l.zeta = 0.25;
  return l;
}
}  // namespace

TEST(NormalForce, IsNeverAttractive) {
  // fast separation: spring + dashpot would pull; the clipped law gives zero
  EXPECT_EQ(normal_force(1000.0, 10.0, 1e-3, -5.0), 0.0);
  EXPECT_DOUBLE_EQ(normal_force(1000.0, 10.0, 1e-3, 0.05), 1.0 + 0.5);
}

TEST(TangentialForce, SticksBelowTheCoulombLimit) {
  double xi = 0.0;
  const TangentialForce t = tangential_force(500.0, 0.5, 2.0, 0.1, 0.01, xi);  // xi = 1e-3
  EXPECT_FALSE(t.sliding);
  EXPECT_DOUBLE_EQ(xi, 1e-3);
  EXPECT_DOUBLE_EQ(t.ft, -0.5);  // -k_t xi, opposing the sliding direction
}

TEST(TangentialForce, SlipResetsSpringToCoulombLimit) {
  double xi = 0.0;
  const TangentialForce t = tangential_force(500.0, 0.5, 2.0, 1.0, 0.01, xi);  // trial -5, cap 1
  EXPECT_TRUE(t.sliding);
  EXPECT_DOUBLE_EQ(t.ft, -1.0);
  EXPECT_DOUBLE_EQ(xi, 1.0 / 500.0);  // the spring carries exactly mu f_n
  // reversing the motion unloads the spring elastically from the limit
  const TangentialForce back = tangential_force(500.0, 0.5, 2.0, -0.1, 0.01, xi);
  EXPECT_FALSE(back.sliding);
  EXPECT_NEAR(back.ft, -500.0 * (0.002 - 0.001), 1e-12);
}

TEST(TangentialForce, NeverExceedsMuTimesNormalForce) {
  double xi = 0.0;
  for (int s = 0; s < 1000; ++s) {
    const double fn = 1.0 + std::sin(0.01 * s);
    const double vt = 3.0 * std::cos(0.037 * s);
    const TangentialForce t = tangential_force(500.0, 0.4, fn, vt, 0.01, xi);
    EXPECT_LE(std::abs(t.ft), 0.4 * fn * (1 + 1e-15));
  }
}

TEST(PairKinematics, RollingWithoutSlipHasNoSlidingVelocity) {
  // i at the origin, j to its right: rolling contact has v_i - v_j = -(omega_i r_i + omega_j r_j) t
  const double ri = 0.5, rj = 0.4, dist = 0.88;
  const double omega_i = 2.0, omega_j = -1.0;
  // t = (0, 1) for n = (1, 0): relative vertical velocity that rolling requires
  const double dvy = -(omega_i * ri + omega_j * rj);
  const PairKinematics k = pair_kinematics(dist, 0.0, dist, ri, rj, 0.0, dvy, omega_i, omega_j);
  EXPECT_NEAR(k.vt, 0.0, 1e-15);
  double xi = 0.0;
  const ContactForce f = contact_force(law_with(0.5), 1.0, k, 1e-3, xi);
  EXPECT_EQ(f.ft, 0.0);
  EXPECT_GT(f.fn, 0.0);
}

TEST(PairKinematics, OverlapNormalAndApproachRate) {
  const PairKinematics k = pair_kinematics(0.6, 0.8, 1.0, 0.55, 0.5, 1.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(k.nx, 0.6, 1e-15);
  EXPECT_NEAR(k.ny, 0.8, 1e-15);
  EXPECT_NEAR(k.delta, 0.05, 1e-15);
  EXPECT_NEAR(k.vn, 0.6, 1e-15);   // i moves toward j along n
  EXPECT_NEAR(k.vt, -0.8, 1e-15);  // (v_i - v_j) . t, t = (-0.8, 0.6)
}

TEST(ContactForce, FrictionlessContactKeepsNoSpring) {
  double xi = 0.3;
  const PairKinematics k = pair_kinematics(0.9, 0.0, 0.9, 0.5, 0.5, 0.0, 1.0, 0.0, 0.0);
  const ContactForce f = contact_force(law_with(0.0), 1.0, k, 1e-3, xi);
  EXPECT_EQ(f.ft, 0.0);
  EXPECT_EQ(xi, 0.0);
}

// Issue 21's variant: a tangential dashpot adds -gamma_t v_t to the spring's force, and on slip
// the spring carries the capped force less the dashpot's part, so that the next step starts
// from the Coulomb limit (as LAMMPS's linear_history)
TEST(TangentialForce, ADashpotAddsItsForceAndSlipKeepsTheCap) {
  double xi = 0.0;
  const TangentialForce stick = tangential_force<true>(500.0, 0.5, 2.0, 0.1, 0.01, xi, 2.0);
  EXPECT_FALSE(stick.sliding);
  EXPECT_DOUBLE_EQ(xi, 1e-3);
  EXPECT_DOUBLE_EQ(stick.ft, -0.5 - 0.2);  // -k_t xi - gamma_t v_t
  xi = 0.0;
  const TangentialForce slip = tangential_force<true>(500.0, 0.5, 2.0, 0.1, 0.01, xi, 20.0);  // trial -2.5, cap 1
  EXPECT_TRUE(slip.sliding);
  EXPECT_DOUBLE_EQ(slip.ft, -1.0);
  EXPECT_NEAR(-500.0 * xi - 20.0 * 0.1, -1.0, 1e-12);  // spring and dashpot together carry the cap
  // undamped, the same slip leaves the spring at the cap alone
  xi = 0.0;
  tangential_force(500.0, 0.5, 2.0, 1.0, 0.01, xi);
  EXPECT_DOUBLE_EQ(xi, 1.0 / 500.0);
}

TEST(ContactForce, TangentialDampingActsOnlyWhenSetAndFrictional) {
  const PairKinematics k = pair_kinematics(0.95, 0.0, 0.95, 0.5, 0.5, 0.0, 0.2, 0.0, 0.0);  // v_t = 0.2
  ContactLaw damped = law_with(0.5);
  damped.tangential_damping = 0.5;
  double xi_plain = 0.0, xi_damped = 0.0;
  const ContactForce plain = contact_force(law_with(0.5), 4.0, k, 1e-3, xi_plain);
  const ContactForce with = contact_force(damped, 4.0, k, 1e-3, xi_damped);
  EXPECT_EQ(xi_plain, xi_damped);
  EXPECT_DOUBLE_EQ(with.ft - plain.ft, -0.5 * 4.0 * 0.2);  // gamma_t = 0.5 gamma_n
  EXPECT_EQ(with.fn, plain.fn);
  ContactLaw frictionless = law_with(0.0);
  frictionless.tangential_damping = 0.5;
  double xi = 0.0;
  EXPECT_EQ(contact_force(frictionless, 4.0, k, 1e-3, xi).ft, 0.0);
}

// Issue 21's rolling variant: the rolling spring below its cap, and reset to it on rolling.
TEST(RollingForce, SticksBelowItsCapAndRollsAtIt) {
  double xr = 0.0;
  EXPECT_DOUBLE_EQ(rolling_force(500.0, 0.1, 2.0, 0.01, 0.01, xr), -500.0 * 1e-4);  // -k_r xi_r, below 0.2
  EXPECT_DOUBLE_EQ(xr, 1e-4);
  xr = 0.0;
  EXPECT_DOUBLE_EQ(rolling_force(500.0, 0.1, 2.0, 1.0, 0.01, xr), -0.2);  // trial -5, cap mu_r f_n = 0.2
  EXPECT_DOUBLE_EQ(xr, 0.2 / 500.0);
  xr = 1e-3;  // no normal force: nothing to resist with, the spring relaxes
  EXPECT_EQ(rolling_force(500.0, 0.1, 0.0, 0.0, 0.01, xr), 0.0);
  EXPECT_EQ(xr, 0.0);
}
