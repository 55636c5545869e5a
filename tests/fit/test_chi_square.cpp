#include "grainflow/fit/chi_square.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace grainflow {

// reference values: scipy.stats.chi2.isf / sf (the same numbers as Abramowitz & Stegun, table 26.8)
TEST(ChiSquare, InverseSurvivalMatchesTabulatedQuantiles) {
  EXPECT_NEAR(chi_square_inverse_survival(1e-3, 1), 10.8276, 1e-3);
  EXPECT_NEAR(chi_square_inverse_survival(1e-3, 4), 18.4668, 1e-3);
  EXPECT_NEAR(chi_square_inverse_survival(1e-3, 30), 59.7030, 1e-3);
  EXPECT_NEAR(chi_square_inverse_survival(0.05, 2), 5.99146, 1e-4);
  EXPECT_NEAR(chi_square_inverse_survival(0.5, 10), 9.34182, 1e-4);
}

TEST(ChiSquare, SurvivalHasTheClosedFormsOfOneAndTwoDegreesOfFreedom) {
  for (double x : {0.1, 1.0, 4.0, 25.0}) {
    EXPECT_NEAR(chi_square_survival(x, 2), std::exp(-0.5 * x), 1e-12) << x;    // Q(1, x/2) = e^(-x/2)
    EXPECT_NEAR(chi_square_survival(x, 1), std::erfc(std::sqrt(0.5 * x)), 1e-12) << x;  // P(|z| > sqrt x)
  }
}

TEST(ChiSquare, RmsBoundOfOnePointIsTheTwoSidedNormalQuantile) {
  EXPECT_NEAR(rms_z_bound(1e-3, 1), 3.2905, 1e-3);  // P(|z| > 3.29) = 0.001
  EXPECT_NEAR(rms_z_bound(1e-3, 4), 2.1487, 1e-3);
  EXPECT_LT(rms_z_bound(1e-3, 100), rms_z_bound(1e-3, 30));  // tends to 1 as n grows
  EXPECT_GT(rms_z_bound(1e-3, 100), 1.0);
}

}  // namespace grainflow
