#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/core/random.hpp"
#include "grainflow/geometry/lees_edwards_box.hpp"

using namespace grainflow;

namespace {
// brute force: the shortest vector among explicit images (x_j + k shift + m Lx, y_j + k Ly)
ImageDisplacement brute_force_image(const LeesEdwardsBox& b, double dx, double dy) {
  ImageDisplacement best{0, 0, 0};
  double best2 = INFINITY;
  for (int k = -3; k <= 3; ++k)
    for (int m = -4; m <= 4; ++m) {
      const double ex = dx + k * b.shift() + m * b.lx(), ey = dy + k * b.ly();
      if (ex * ex + ey * ey < best2) {
        best2 = ex * ex + ey * ey;
        best = {ex, ey, static_cast<double>(k)};
      }
    }
  return best;
}
}  // namespace

TEST(LeesEdwardsBox, MinimumImageIsTheShortestOfAllImages) {
  Random rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    LeesEdwardsBox box(rng.uniform(5, 40), rng.uniform(5, 40), 0.1);
    box.set_shift(rng.uniform(-100, 100));  // any strain, shifts far beyond Lx
    // pairs no farther apart than a quarter cell, where the minimum image is unique
    const double xi = rng.uniform(0, box.lx()), yi = rng.uniform(0, box.ly());
    const double ang = rng.uniform(0, 2 * M_PI), r = rng.uniform(0, 0.25 * std::min(box.lx(), box.ly()));
    double xj = xi + r * std::cos(ang), yj = yi + r * std::sin(ang), vx = 0.0;
    box.wrap(xj, yj, vx);
    const ImageDisplacement got = box.minimum_image(xj - xi, yj - yi);
    const ImageDisplacement want = brute_force_image(box, xj - xi, yj - yi);
    EXPECT_NEAR(got.dx, want.dx, 1e-9);
    EXPECT_NEAR(got.dy, want.dy, 1e-9);
    EXPECT_EQ(got.k, want.k);
    EXPECT_NEAR(std::hypot(got.dx, got.dy), r, 1e-9);
  }
}

TEST(LeesEdwardsBox, WrapKeepsAParticleOnItsOwnImage) {
  LeesEdwardsBox box(20.0, 10.0, 0.5);
  box.set_shift(7.3);
  // one cell up: x gains the shift, vx the jump; wrapping must undo exactly that
  double x = 3.0 + 7.3, y = 4.0 + 10.0, vx = 1.0 + 0.5 * 10.0;
  box.wrap(x, y, vx);
  EXPECT_NEAR(x, 3.0, 1e-12);
  EXPECT_NEAR(y, 4.0, 1e-12);
  EXPECT_NEAR(vx, 1.0, 1e-12);
  // two cells down
  x = 3.0 - 2 * 7.3 + 40.0;
  y = 4.0 - 20.0;
  vx = 1.0 - 2 * 5.0;
  box.wrap(x, y, vx);
  EXPECT_NEAR(x, 3.0, 1e-12);
  EXPECT_NEAR(y, 4.0, 1e-12);
  EXPECT_NEAR(vx, 1.0, 1e-12);
}

TEST(LeesEdwardsBox, WrapOfATinyNegativeHeightStaysConsistent) {
  LeesEdwardsBox box(20.0, 10.0, 0.5);
  box.set_shift(7.3);
  double x = 3.0, y = -1e-17, vx = 0.0;  // -1e-17 + 10 rounds to 10
  box.wrap(x, y, vx);
  EXPECT_GE(y, 0.0);
  EXPECT_LT(y, 10.0);
  // the point is still the same physical point: its image displacement to (3, 0) is ~0
  const ImageDisplacement r = box.minimum_image(x - 3.0, y - 0.0);
  EXPECT_NEAR(r.dx, 0.0, 1e-12);
  EXPECT_NEAR(r.dy, 0.0, 1e-12);
}

TEST(LeesEdwardsBox, ShiftKeepsItsPrecisionAfterAMillionCrossings) {
  // advance the shift through 1e6 periods of Lx in uneven increments and compare with the
  // same sum done in extended precision: the wrapped shift must not drift
  const double lx = 100.0, ly = 97.3, gd = 0.1, dt = 2.8540596094552;  // gd Ly dt ~ 27.77
  LeesEdwardsBox box(lx, ly, gd);
  const long long steps = 3600000;  // ~1.0e6 periods of Lx
  for (long long s = 0; s < steps; ++s) box.advance_shift(dt);
  const long double inc = static_cast<long double>(gd * ly * dt);
  const long double exact = std::fmod(static_cast<long double>(steps) * inc, static_cast<long double>(lx));
  EXPECT_NEAR(box.shift(), static_cast<double>(exact), 1e-7);
  EXPECT_GE(box.shift(), 0.0);
  EXPECT_LT(box.shift(), lx);
}

TEST(LeesEdwardsBox, ImageVelocityCarriesTheJump) {
  LeesEdwardsBox box(20.0, 12.0, 0.25);
  EXPECT_DOUBLE_EQ(box.velocity_jump(), 3.0);
  EXPECT_DOUBLE_EQ(box.image_vx(1.0, 1), 4.0);
  EXPECT_DOUBLE_EQ(box.image_vx(1.0, -1), -2.0);
}

TEST(LeesEdwardsBox, ContainsExactlyWhereWrapChangesNothing) {
  LeesEdwardsBox box(10.0, 8.0, 0.3);
  box.set_shift(2.5);
  const double xs[] = {-1e-12, 0.0, 3.0, std::nextafter(10.0, 0.0), 10.0, 12.0};
  const double ys[] = {-1e-12, 0.0, 4.0, std::nextafter(8.0, 0.0), 8.0, 9.0};
  for (double x0 : xs)
    for (double y0 : ys) {
      double x = x0, y = y0, vx = 1.0;
      box.wrap(x, y, vx);
      const bool unchanged = x == x0 && y == y0 && vx == 1.0;
      EXPECT_EQ(box.contains(x0, y0), unchanged) << x0 << ", " << y0;
    }
  // a non-finite position is never inside (the drift then runs its wrap scan)
  EXPECT_FALSE(box.contains(std::nan(""), 4.0));
  EXPECT_FALSE(box.contains(3.0, std::nan("")));
}
