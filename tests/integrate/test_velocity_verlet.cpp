// The vectorised drift defers the Lees-Edwards wrap to a scan after its loop; it must move every
// grain exactly as the per-grain reference (move, rescale, wrap) does, for grains that stay
// inside and for grains that leave through each side.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "grainflow/integrate/velocity_verlet.hpp"

using namespace grainflow;

TEST(VelocityVerlet, DriftWrapsExactlyTheGrainsThatLeaveAsTheReferenceDoes) {
  const LeesEdwardsBox old_box(10.0, 8.0, 0.3);
  LeesEdwardsBox box = old_box;
  box.set_shift(2.5);
  const CellRescale scale{1.0, 1.0 + 1e-4};
  const double dt = 0.05;
  Particles p;
  p.resize(9);
  // inside, and leaving through the top, the bottom, the right, the left and two corners
  const double x0[] = {5.0, 5.0, 5.0, 9.99, 0.01, 9.99, 0.01, 3.0, 7.0};
  const double y0[] = {4.0, 7.99, 0.01, 4.0, 4.0, 7.99, 0.01, 2.0, 6.0};
  const double vx0[] = {0.3, 0.1, -0.2, 1.0, -1.0, 1.0, -1.0, 0.0, -0.4};
  const double vy0[] = {0.1, 1.0, -1.0, 0.0, 0.0, 1.0, -1.0, 0.2, 0.0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.set_disk(i, 0.5, 1.0);
    p.x[i] = x0[i];
    p.y[i] = y0[i];
    p.vx[i] = vx0[i];
    p.vy[i] = vy0[i];
  }
  DisplacementSinceBuild moved;
  moved.reset(p.size());
  const Particles before = p;
  const double d2 = drift_range(p, old_box, box, scale, dt, moved, 0, p.size());

  double max_d2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = (before.x[i] + dt * before.vx[i]) * scale.sx;
    double y = (before.y[i] + dt * before.vy[i]) * scale.sy;
    // the mean flow follows the rescale of y (CellRescale::mean_flow)
    double vx =
        before.vx[i] + old_box.shear_rate() * (scale.sy - 1.0) * (before.y[i] + dt * before.vy[i] - 0.5 * old_box.ly());
    box.wrap(x, y, vx);
    EXPECT_EQ(p.x[i], x) << "grain " << i;
    EXPECT_EQ(p.y[i], y) << "grain " << i;
    EXPECT_NEAR(p.vx[i], vx, 1e-13) << "grain " << i;  // the mean-flow gain may be fused or not
    EXPECT_GE(p.x[i], 0.0);
    EXPECT_LT(p.x[i], box.lx());
    EXPECT_GE(p.y[i], 0.0);
    EXPECT_LT(p.y[i], box.ly());
    const double ux = before.vx[i] - old_box.shear_rate() * (before.y[i] - 0.5 * old_box.ly());
    EXPECT_DOUBLE_EQ(moved.dx[i], ux * dt);
    EXPECT_DOUBLE_EQ(moved.dy[i], before.vy[i] * dt);
    max_d2 = std::max(max_d2, moved.dx[i] * moved.dx[i] + moved.dy[i] * moved.dy[i]);
  }
  EXPECT_EQ(d2, max_d2);
  // the grains through the top and bottom took the shift and the velocity jump
  EXPECT_NEAR(p.vx[1], before.vx[1] - box.velocity_jump(), 1e-3);
  EXPECT_NEAR(p.vx[2], before.vx[2] + box.velocity_jump(), 1e-3);
}

// Issue 20: the height control rescales y and, with it, the Lees-Edwards jump gammadot Ly; the
// grains' velocities must follow, or every change of Ly leaves a slip gammadot dLy across the
// boundary y = 0 alone. A grain moving with the mean flow before the rescale moves with it
// after, and any grain keeps its velocity relative to the mean flow, u = v - gammadot (y - Ly/2).
TEST(VelocityVerlet, RescaleOfTheHeightKeepsTheVelocityRelativeToTheMeanFlow) {
  const double gd = 0.5, dt = 1e-3, s = 1.0 + 1e-3;
  const LeesEdwardsBox old_box(10.0, 8.0, gd);
  LeesEdwardsBox box = old_box;
  box.set_lengths(10.0, 8.0 * s);
  for (bool mean_flow : {true, false}) {
    Particles p;
    p.resize(5);
    const double y0[] = {0.5, 2.0, 4.0, 6.0, 7.5};
    const double u0[] = {0.0, 0.1, -0.2, 0.0, 0.3};
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.set_disk(i, 0.5, 1.0);
      p.x[i] = 5.0;
      p.y[i] = y0[i];
      p.vx[i] = gd * (y0[i] - 0.5 * old_box.ly()) + u0[i];
      p.vy[i] = 0.0;
    }
    DisplacementSinceBuild moved;
    moved.reset(p.size());
    CellRescale scale{1.0, s};
    scale.mean_flow = mean_flow;
    drift_range(p, old_box, box, scale, dt, moved, 0, p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double u = p.vx[i] - gd * (p.y[i] - 0.5 * box.ly());
      if (mean_flow)
        EXPECT_NEAR(u, u0[i], 1e-14) << "grain " << i;
      else  // the old scheme: v_x unchanged, so u is off by -gammadot (s - 1)(y - Ly/2)
        EXPECT_NEAR(u, u0[i] - gd * (s - 1.0) * (y0[i] - 0.5 * old_box.ly()), 1e-12) << "grain " << i;
    }
  }
}

TEST(VelocityVerlet, KickAndDriftOnThreeThreadsMatchesOneThread) {
  const LeesEdwardsBox box(30.0, 30.0, 0.1);
  Particles a;
  a.resize(1001);  // not a multiple of the thread count
  for (std::size_t i = 0; i < a.size(); ++i) {
    a.set_disk(i, 0.4 + 0.2 * static_cast<double>(i % 7) / 7.0, 1.0);
    a.x[i] = std::fmod(0.37 * static_cast<double>(i), 30.0);
    a.y[i] = std::fmod(0.61 * static_cast<double>(i), 30.0);
    a.vx[i] = std::sin(static_cast<double>(i));
    a.vy[i] = std::cos(static_cast<double>(i));
    a.fx[i] = 3.0 * std::cos(0.5 * static_cast<double>(i));
    a.fy[i] = -2.0 * std::sin(0.3 * static_cast<double>(i));
    a.torque[i] = 0.1 * static_cast<double>(i % 5);
  }
  Particles b = a;
  DisplacementSinceBuild ma, mb;
  ma.reset(a.size());
  mb.reset(b.size());
  const double da = kick_and_drift(a, 0.01, box, box, {}, 0.02, ma, 1);
  const double db = kick_and_drift(b, 0.01, box, box, {}, 0.02, mb, 3);
  EXPECT_EQ(da, db);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.omega, b.omega);
  EXPECT_EQ(ma.dx, mb.dx);
  EXPECT_GT(da, 0.0);
  EXPECT_GT(a.omega[4], 0.0);  // the kick reached the rotation
}
