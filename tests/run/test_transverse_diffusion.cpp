// A run's transverse MSD equals the one computed by brute force from the grains' own velocities
// integrated step by step (no unwrapping, no rescale to remove), and a run reports D and the
// vortex size with their errors.
#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/run/shear_preparation.hpp"
#include "grainflow/run/shear_run.hpp"
#include "grainflow/run/transverse_diffusion.hpp"

using namespace grainflow;

TEST(TransverseDiffusion, TheUnwrappedDisplacementIsTheIntegralOfTheGrainsOwnVelocity) {
  ShearRunSpec s;
  s.inertial_number = 0.3;
  s.n = 300;
  s.threads = 1;
  nlohmann::json prep;
  auto sim = prepare_shear(s, prep);
  const MeasurementPlan plan = plan_for(s.inertial_number, s.softness, sim->dt(), 20.0, 10);
  TransverseDiffusion part(*sim, plan);
  // the brute force: y_own += v_y dt each step (the drift's own displacement; the height
  // control's rescale and the boundary's wrap change y, not v_y)
  std::vector<double> own(s.n, 0.0);
  std::int64_t steps = 0;
  double crossings = 0.0;
  part.sample(*sim);  // the reference
  for (int k = 0; k < 40; ++k) {
    for (std::int64_t j = 0; j < plan.steps_per_sample; ++j) {
      const Particles& p = sim->particles();
      std::vector<double> y0(s.n);
      for (std::size_t i = 0; i < p.size(); ++i) y0[p.id[i]] = p.y[i];
      // half-step velocity of the drift: the mean of the velocities before and after the step
      std::vector<double> v0(s.n);
      for (std::size_t i = 0; i < p.size(); ++i) v0[p.id[i]] = p.vy[i];
      sim->step();
      ++steps;
      const Particles& q = sim->particles();
      for (std::size_t i = 0; i < q.size(); ++i) {
        own[q.id[i]] += 0.5 * (v0[q.id[i]] + q.vy[i]) * sim->dt();
        if (std::abs(q.y[i] - y0[q.id[i]]) > 0.5 * sim->box().ly()) crossings += 1.0;
      }
    }
    part.sample(*sim);
  }
  ASSERT_GT(crossings, 0.0) << "no grain crossed the boundary: the test would not test it";
  double sq = 0.0, err = 0.0;
  for (std::size_t i = 0; i < s.n; ++i) {
    sq += own[i] * own[i];
    err += (part.displacement()[i] - own[i]) * (part.displacement()[i] - own[i]);
  }
  // the trapezoid of v_y against velocity Verlet's drift: differences of order dt^2 a step
  EXPECT_LT(std::sqrt(err / sq), 2e-3) << "rms displacement " << std::sqrt(sq / static_cast<double>(s.n)) << " d over "
                                       << steps << " steps";
}

TEST(TransverseDiffusion, ARunReportsDAndTheVortexSizeWithErrors) {
  ShearRunSpec s;
  s.inertial_number = 0.2;
  s.n = 600;
  s.strain = 12.0;
  s.threads = 2;
  const nlohmann::json r = run_shear(s);
  const nlohmann::json& o = r["observables"];
  ASSERT_TRUE(o["D_over_d2gd"]["value"].is_number()) << o["D_over_d2gd"].dump();
  EXPECT_GT(o["D_over_d2gd"]["value"].get<double>(), 0.0);
  EXPECT_TRUE(o["D_over_d2gd"]["stderr"].is_number());
  EXPECT_GT(r["transverse_diffusion"]["log_slope"].get<double>(), 0.7);  // diffusive beyond a strain unit
  EXPECT_LT(r["transverse_diffusion"]["log_slope"].get<double>(), 1.5);
  ASSERT_TRUE(o["vortex_size"]["value"].is_number()) << o["vortex_size"].dump();
  EXPECT_GT(o["vortex_size"]["value"].get<double>(), 1.0);
  EXPECT_LE(o["vortex_size"]["value"].get<double>(),
            0.5 * r["velocity_field"]["grid"][0].get<double>() * r["velocity_field"]["cell"][0].get<double>() + 1e-9);
  EXPECT_TRUE(o["long_wave_share"]["value"].is_number());
  // the lengths read off C_yy carry an error the size study found too small: marked approximate,
  // with the reason wherever they have an error at all
  for (const char* length : {"vortex_size", "C_yy_first_zero"}) {
    EXPECT_FALSE(o[length]["reliable"].get<bool>()) << length;
    if (o[length]["stderr"].is_number()) {
      EXPECT_TRUE(o[length].contains("approximate_because")) << length;
    }
  }
}
