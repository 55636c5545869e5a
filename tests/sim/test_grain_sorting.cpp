// Sorting grains in memory changes nothing physical: each grain (by id) follows the same
// trajectory and keeps its contact springs.
#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/sim/shear_run.hpp"
#include "grainflow/sim/state_io.hpp"

using namespace grainflow;

namespace {
struct ById {
  std::vector<double> x, y, omega;
};

ById run(int sort_every) {
  ShearRunSpec s;
  s.inertial_number = 0.1;
  s.n = 600;
  s.seed = 5;
  nlohmann::json prep;
  auto sim = prepare_shear(s, prep);  // same packing either way (made with the default sort)
  SimParams params = sim->params();
  params.sort_every_builds = sort_every;
  // through a saved state: grains, cell and springs keyed by grain id
  SavedState saved = state_from_json(state_to_json(*sim, {}), "memory");
  Simulation again(params, saved.grains, saved.box);
  restore_history(again, saved);
  again.run_steps(1500);
  const Particles& p = again.particles();
  ById out{std::vector<double>(p.size()), std::vector<double>(p.size()), std::vector<double>(p.size())};
  for (std::size_t k = 0; k < p.size(); ++k) {
    out.x[p.id[k]] = p.x[k];
    out.y[p.id[k]] = p.y[k];
    out.omega[p.id[k]] = p.omega[k];
  }
  EXPECT_GT(again.list_builds(), 2);
  return out;
}
}  // namespace

TEST(GrainSorting, EveryGrainFollowsTheSameTrajectoryWhenSorted) {
  const ById sorted = run(1), unsorted = run(0);
  for (std::size_t i = 0; i < sorted.x.size(); ++i) {
    // only the order of floating-point sums differs: agreement far below any physical scale
    EXPECT_NEAR(sorted.x[i], unsorted.x[i], 1e-8);
    EXPECT_NEAR(sorted.y[i], unsorted.y[i], 1e-8);
    EXPECT_NEAR(sorted.omega[i], unsorted.omega[i], 1e-6);
  }
}
