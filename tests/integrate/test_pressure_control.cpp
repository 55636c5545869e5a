#include <gtest/gtest.h>

#include "grainflow/integrate/pressure_control.hpp"

using namespace grainflow;

TEST(PressureControl, ExpandsWhenOverPressuredAndShrinksWhenUnder) {
  PressureControl pc{1.0, 10.0, 10.0};
  EXPECT_GT(pc.log_increment(1.2, 0.0, 1e-3), 0.0);
  EXPECT_LT(pc.log_increment(0.8, 0.0, 1e-3), 0.0);
  EXPECT_EQ(pc.log_increment(1.0, 5.0, 1e-3), 0.0);
}

TEST(PressureControl, SoftCellFollowsTheExplicitFirstOrderLaw) {
  PressureControl pc{1.0, 10.0, 10.0};
  EXPECT_DOUBLE_EQ(pc.log_increment(1.5, 0.0, 1e-3), 1e-3 * 0.5 / 10.0);
}

TEST(PressureControl, StiffCellTakesTheImplicitStepThatLandsOnTarget) {
  // linear cell sigma(eps) = sigma0 - S eps: backward Euler cannot overshoot the target
  PressureControl pc{1.0, 1e-3, 10.0};
  const double S = 1e5, dt = 1e-4, sigma0 = 1.5;
  const double eps = pc.log_increment(sigma0, S, dt);
  const double after = sigma0 - S * eps;
  EXPECT_GT(after, 1.0);
  EXPECT_LT(after, sigma0);
}
