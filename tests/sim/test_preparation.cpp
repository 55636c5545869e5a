// Preparation: the random gas has the asked aspect ratio, and the compression keeps it; the
// start of shear adds the affine profile, or leaves the grains at rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "grainflow/core/input_error.hpp"
#include "grainflow/sim/preparation.hpp"
#include "grainflow/sim/shear_run.hpp"

using namespace grainflow;

TEST(Preparation, TheGasAndThePackingHaveTheAskedAspectRatio) {
  for (double aspect : {0.5, 1.0, 3.0}) {
    ShearRunSpec s;
    s.n = 600;
    s.aspect = aspect;
    s.inertial_number = 0.1;
    nlohmann::json prep;
    auto sim = prepare_shear(s, prep);
    const double ratio = sim->box().lx() / sim->box().ly();
    EXPECT_NEAR(ratio / aspect, 1.0, 0.05) << "aspect " << aspect;  // each side held at P separately
    for (std::size_t i = 0; i < sim->particles().size(); ++i)
      ASSERT_TRUE(sim->box().contains(sim->particles().x[i], sim->particles().y[i]));
  }
}

TEST(Preparation, AnElongatedCellNeedsMoreGrainsForTheListReach) {
  ShearRunSpec s;
  const std::size_t square = smallest_grain_count(s);
  // the shorter side is sqrt(area / 4): four times the grains
  for (double aspect : {4.0, 0.25}) {
    s.aspect = aspect;
    EXPECT_GE(smallest_grain_count(s), 4 * (square - 1)) << aspect;
    EXPECT_LE(smallest_grain_count(s), 4 * square) << aspect;
  }
  s.aspect = 20.0;
  EXPECT_THROW(s.validate(), InputError);
}

TEST(Preparation, ShearStartsFromTheAffineProfileOrFromRest) {
  ShearRunSpec s;
  s.n = 300;
  s.inertial_number = 0.2;
  nlohmann::json prep;
  auto affine = prepare_shear(s, prep);
  s.start_from_rest = true;
  auto rest = prepare_shear(s, prep);
  // the same packing: the two differ by the affine profile and the mean rotation exactly
  const Particles &a = affine->particles(), &r = rest->particles();
  ASSERT_EQ(a.y, r.y);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.vx[i] - r.vx[i], 0.2 * (a.y[i] - 0.5 * affine->box().ly()), 1e-12);
    EXPECT_NEAR(a.omega[i] - r.omega[i], -0.1, 1e-12);
    EXPECT_EQ(a.vy[i], r.vy[i]);
  }
  EXPECT_EQ(rest->box().shear_rate(), 0.2);  // the images move either way
}

TEST(Preparation, DiagnosticOptionsEnterTheRecordKeyOnlyWhenSet) {
  ShearRunSpec s;
  const nlohmann::json plain = run_parameters(s);
  EXPECT_FALSE(plain.contains("aspect"));
  EXPECT_FALSE(plain.contains("start_from_rest"));
  EXPECT_FALSE(plain.contains("positions_only_rescale"));
  s.aspect = 2.0;
  s.start_from_rest = true;
  s.positions_only_rescale = true;
  const nlohmann::json set = run_parameters(s);
  EXPECT_EQ(set["aspect"], 2.0);
  EXPECT_EQ(set["start_from_rest"], true);
  EXPECT_EQ(set["positions_only_rescale"], true);
}
