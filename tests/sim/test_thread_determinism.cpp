// The same seed gives bitwise the same trajectory on 1 and 2 threads: the force pass's grain
// blocks depend on N alone (1200 grains: three blocks, pairs across their edges through slots),
// and reductions add fixed chunks in order.
#include <gtest/gtest.h>

#include "grainflow/run/shear_run.hpp"

using namespace grainflow;

namespace {
Particles sheared_state(int threads, bool keep_pair_forces = true) {
  ShearRunSpec s;
  s.inertial_number = 0.1;
  s.n = 1200;
  s.threads = threads;
  s.min_grains_per_thread = 1;  // threaded even at this size
  s.seed = 8;
  nlohmann::json prep;
  auto sim = prepare_shear(s, prep);
  sim->keep_pair_forces(keep_pair_forces);
  sim->run_steps(3000);
  return sim->particles();
}
}  // namespace

TEST(ThreadDeterminism, KeepingThePairForcesDoesNotChangeTheTrajectory) {
  // every pair's force written to its slot, or only those into later blocks: the same sums
  for (int threads : {1, 2}) {
    const Particles a = sheared_state(threads, true), b = sheared_state(threads, false);
    EXPECT_EQ(a.x, b.x) << threads << " threads";
    EXPECT_EQ(a.vx, b.vx) << threads << " threads";
    EXPECT_EQ(a.omega, b.omega) << threads << " threads";
  }
}

TEST(ThreadDeterminism, OneTwoAndThreeThreadsGiveTheSameTrajectory) {
  // three threads split the 1200 grains and the pair chunks unevenly
  const Particles a = sheared_state(1);
  for (int threads : {2, 3}) {
    const Particles b = sheared_state(threads);
    EXPECT_EQ(a.x, b.x) << threads << " threads";
    EXPECT_EQ(a.y, b.y) << threads << " threads";
    EXPECT_EQ(a.vx, b.vx) << threads << " threads";
    EXPECT_EQ(a.vy, b.vy) << threads << " threads";
    EXPECT_EQ(a.omega, b.omega) << threads << " threads";
  }
}

// The measurement is threaded too (issue 32): its sums run over fixed chunks of grains, pairs or
// grid rows, added in chunk order (its histograms stay on one thread), so a record reads the
// same on 1, 2 and 3 threads, bit for bit: every observable with its error, the
// PDFs, psi, the layers, the velocity field, the diffusion and every series behind them.
TEST(ThreadDeterminism, ARunsRecordIsTheSameOnOneTwoAndThreeThreads) {
  auto record = [](int threads) {
    ShearRunSpec s;
    s.inertial_number = 0.3;
    s.n = 1200;
    s.strain = 3.0;
    s.threads = threads;
    s.min_grains_per_thread = 1;
    s.min_grains_per_measurement_thread = 1;  // the measurement threaded too
    s.seed = 5;
    return run_shear(s);
  };
  const nlohmann::json a = record(1);
  ASSERT_TRUE(a["observables"]["vortex_size"].contains("value"));
  ASSERT_GT(a["psi"]["psi"].size(), 10u);
  for (int threads : {2, 3}) {
    const nlohmann::json b = record(threads);
    for (const char* k :
         {"observables", "pdfs", "psi", "layers", "velocity_profile", "velocity_field", "transverse_diffusion",
          "beta_definitions", "series", "steady_state", "homogeneity", "finite_size"})
      EXPECT_EQ(a[k], b[k]) << k << " on " << threads << " threads";
  }
}
