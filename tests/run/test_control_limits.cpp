#include <gtest/gtest.h>

#include "grainflow/run/control_limits.hpp"
#include "grainflow/run/shear_run.hpp"

using namespace grainflow;

// The record says when the height control makes an error approximate (docs/model.md section 12):
// a steady window shorter than kMinControlTimes response times marks every error so, and phi,
// which is the height itself, counts its independent samples with at least the control's time.
TEST(ControlLimits, ErrorsTheHeightControlHasNotSampledAreMarkedApproximate) {
  auto run = [](double strain, double response_strain) {
    ShearRunSpec s;
    s.inertial_number = 0.1;
    s.n = 300;
    s.strain = strain;
    s.threads = 1;
    s.seed = 8;
    s.response_strain = response_strain;
    // a trajectory with the case below (phi's own n_eff above 20, the control's below): seeds
    // 1, 5, 7 and 8 of 1-8 have it (phi's n_eff 28-37), the others 15-19 (2026-12-25)
    s.preparation = PreparationMethod::Compression;
    return run_shear(s)["observables"];
  };
  // 3 strain units are fewer than 5 response times of 1 strain unit, more than 5 of 0.1
  const nlohmann::json slow = run(3.0, 1.0), fast = run(3.0, 0.1);
  for (const char* k : {"F", "dv_over_gd", "A", "mu_eff"}) {
    EXPECT_FALSE(slow[k]["reliable"].get<bool>()) << k;
    EXPECT_TRUE(slow[k].contains("approximate_because")) << k;
    EXPECT_FALSE(fast[k].contains("approximate_because")) << k;
  }
  EXPECT_TRUE(fast["F"]["reliable"].get<bool>());
  // 15 strain units: 300 samples, about 290 steady, over 2 x 20 samples of the control: 7 < 20
  const nlohmann::json long_run = run(15.0, 1.0);
  EXPECT_TRUE(long_run["F"]["reliable"].get<bool>());
  EXPECT_GE(long_run["phi"]["n_eff"].get<double>(), 20.0);  // its own autocovariance says reliable ...
  EXPECT_FALSE(long_run["phi"]["reliable"].get<bool>());    // ... the control's time says not
  EXPECT_EQ(long_run["phi"]["approximate_because"],
            "fewer than 20 independent samples when counted with the height control's response time");
}
