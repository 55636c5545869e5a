// Blow-up detection: a time step past the integrator's stability limit, an overlap above the
// limit and an energy runaway are each caught with a diagnostic; a blown-up run saves its state
// and writes no result. Large initial overlaps within the limit relax without blowing up.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "grainflow/core/input_error.hpp"
#include "grainflow/run/shear_run.hpp"
#include "grainflow/sim/health_check.hpp"
#include "grainflow/sim/preparation.hpp"

using namespace grainflow;

namespace {

// a packing of 200 disks at K = 1e-3 at rest at P, the affine shear of I = 0.1 added, made once
const Simulation& sheared_packing() {
  static std::unique_ptr<Simulation> sim = [] {
    ShearRunSpec s;
    s.n = 200;
    s.seed = 3;
    nlohmann::json prep;
    return prepare_shear(s, prep);
  }();
  return *sim;
}

// the same state stepped with dt = t_c / nc; the first problem met, or "" after `strain`
std::string run_at(double nc, double strain) {
  const Simulation& base = sheared_packing();
  SimParams params = base.params();
  params.steps_per_collision = nc;
  Simulation sim(params, base.particles(), base.box());
  sim.set_shear_rate(0.1);
  const auto steps = static_cast<std::int64_t>(strain / (0.1 * sim.dt()));
  try {
    for (std::int64_t k = 1; k <= steps; ++k) {
      sim.step();
      if (k % 50 == 0)
        if (const HealthCheck h = check_health(sim, {}); !h.problem.empty()) return h.problem;
    }
  } catch (const SimulationError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(HealthCheck, TheAcceptedStepIsStableAndTheRefusedOnesBlowUp) {
  // n_c >= 5 is accepted; the scan shows where velocity Verlet on this packing breaks down
  std::map<double, std::string> outcome;
  for (double nc : {1.0, 1.5, 1.75, 2.0, 3.0, 5.0}) {
    outcome[nc] = run_at(nc, 2.0);
    std::printf("n_c = %-4g %s\n", nc, outcome[nc].empty() ? "stable over 2 strain units" : outcome[nc].c_str());
  }
  EXPECT_EQ(outcome[5.0], "");
  EXPECT_EQ(outcome[3.0], "");
  EXPECT_NE(outcome[1.0], "");
  EXPECT_NE(outcome[1.5], "");
}

TEST(HealthCheck, AnOverlapAboveTheLimitIsNamedWithItsGrains) {
  Particles p;
  p.resize(2);
  p.set_disk(0, 0.5, 1.0);
  p.set_disk(1, 0.5, 1.0);
  p.x = {2.0, 2.7};  // overlap 0.3 d
  p.y = {2.0, 2.0};
  SimParams params;
  params.control = CellControl::Fixed;
  Simulation sim(params, p, LeesEdwardsBox(6.0, 6.0, 0.0));
  const HealthCheck h = check_health(sim, {});
  EXPECT_NEAR(h.overlap.fraction, 0.3, 1e-12);
  EXPECT_TRUE(h.problem.find("overlap of grains 0 and 1 is 0.3 ") == 0 ||
              h.problem.find("overlap of grains 1 and 0 is 0.3 ") == 0)
      << h.problem;
  HealthLimits lenient;
  lenient.max_overlap = 0.5;
  EXPECT_EQ(check_health(sim, lenient).problem, "");
}

TEST(HealthCheck, AKineticStressFarAboveThePressureIsAnEnergyRunaway) {
  SimParams params = sheared_packing().params();
  Particles p = sheared_packing().particles();
  // v_y = +-20 d/t_i: a kinetic stress of phi rho v^2, about 300 P, whatever the packing's own velocities
  for (std::size_t i = 0; i < p.size(); ++i) p.vy[i] = i % 2 == 0 ? 20.0 : -20.0;
  Simulation sim(params, p, sheared_packing().box());
  const HealthCheck h = check_health(sim, {});
  EXPECT_GT(h.kinetic_stress, 100.0);
  EXPECT_NE(h.problem.find("energy runaway"), std::string::npos) << h.problem;
  EXPECT_EQ(check_health(sheared_packing(), {}).problem, "");
}

TEST(HealthCheck, LargeInitialOverlapsWithinTheLimitRelaxToThePressure) {
  // squeeze a packing at P by 8% in each direction: overlaps of ~0.1 d, a hundred times the
  // usual K d, holding an elastic energy of order 10 P d^2 per contact
  const Simulation& base = sheared_packing();
  Particles p = base.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] *= 0.92;
    p.y[i] *= 0.92;
    p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
  }
  SimParams params = base.params();
  Simulation sim(params, p, LeesEdwardsBox(0.92 * base.box().lx(), 0.92 * base.box().ly(), 0.0));
  const double initial = check_health(sim, {}).overlap.fraction;
  EXPECT_GT(initial, 0.08);
  const CompressionReport rep = compress_to_pressure(sim, 400.0);
  EXPECT_TRUE(rep.converged);
  EXPECT_NEAR(rep.sigma_yy_over_P, 1.0, 0.01);
  EXPECT_LT(check_health(sim, {}).overlap.fraction, 0.02);
}

TEST(HealthCheck, ABlownUpRunSavesItsStateAndWritesNoResult) {
  const std::string dir = testing::TempDir() + "/blowup";
  std::filesystem::create_directories(dir);
  ShearRunSpec s;
  s.n = 200;
  s.strain = 1.0;
  s.max_overlap = 1e-4;  // below the overlaps of this packing: the check must trip
  s.failure_state = dir + "/state.json";
  std::filesystem::remove(s.failure_state);
  try {
    run_shear(s);
    FAIL() << "the run should have stopped";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("blew up"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--max-overlap"), std::string::npos) << msg;
    EXPECT_NE(msg.find("state saved to " + s.failure_state), std::string::npos) << msg;
  }
  std::ifstream in(s.failure_state);
  const nlohmann::json saved = nlohmann::json::parse(in);
  EXPECT_NE(saved["failure"]["diagnosis"].get<std::string>().find("overlap"), std::string::npos);
  EXPECT_EQ(saved["grains"]["x"].size(), 200u);
}
