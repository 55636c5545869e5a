// Steady homogeneous shear of ~1000 disks: a linear mean velocity profile of slope gammadot
// (no standing wave across the height) and a time-averaged sigma_yy equal to P.
#include <gtest/gtest.h>

#include "grainflow/sim/shear_run.hpp"

using namespace grainflow;

namespace {
nlohmann::json sheared(double I, double strain) {
  ShearRunSpec s;
  s.inertial_number = I;
  s.softness = 1e-3;
  s.n = 1000;
  s.strain = strain;
  s.threads = 2;
  s.seed = 4;
  return run_shear(s);
}

void expect_steady_homogeneous_shear(const nlohmann::json& r) {
  const auto& prof = r["velocity_profile"];
  EXPECT_NEAR(prof["slope_over_gd"].get<double>(), 1.0, 0.05);
  EXPECT_LT(prof["max_deviation_over_gd_ly"].get<double>(), 0.03);
  EXPECT_NEAR(r["observables"]["sigma_yy_over_P"]["value"].get<double>(), 1.0, 0.02);
  const double mu = r["observables"]["mu_eff"]["value"].get<double>();
  EXPECT_GT(mu, 0.2);  // frictional grains, mu_p = 0.5: mu_eff(I) ~ 0.3 - 0.5 in this range
  EXPECT_LT(mu, 0.7);
}
}  // namespace

TEST(SteadyShear, LinearProfileAndPressureAtI0p1) { expect_steady_homogeneous_shear(sheared(0.1, 10.0)); }

TEST(SteadyShear, LinearProfileAndPressureAtI0p3) { expect_steady_homogeneous_shear(sheared(0.3, 20.0)); }
