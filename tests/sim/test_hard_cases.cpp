// Hard cases of the sheared cell (docs/robustness.md): the frictionless and elastic limits, a
// size ratio of 10, a handful of grains, the Lees-Edwards shift after 10^7 strain units, and
// the whole run's determinism. Each checks that the run is stable and says what it should.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "grainflow/core/input_error.hpp"
#include "grainflow/neighbor/verlet_list.hpp"
#include "grainflow/run/shear_run.hpp"
#include "grainflow/sim/health_check.hpp"

using namespace grainflow;

namespace {

ShearRunSpec spec(double I, std::size_t n, double strain) {
  ShearRunSpec s;
  s.inertial_number = I;
  s.n = n;
  s.strain = strain;
  s.threads = 2;
  s.seed = 5;
  return s;
}

double value(const nlohmann::json& r, const char* k) { return r["observables"][k]["value"].get<double>(); }

void expect_steady(const nlohmann::json& r) {
  EXPECT_TRUE(r["steady_state"]["drift"]["stationary"].get<bool>()) << r["steady_state"]["drift"].dump();
  EXPECT_NEAR(value(r, "sigma_yy_over_P"), 1.0, 0.02);
  for (const char* k : {"F", "dv_over_gd", "A", "Psi_gd", "mu_eff", "phi"}) {
    EXPECT_TRUE(std::isfinite(value(r, k))) << k;
    EXPECT_TRUE(r["observables"][k]["stderr"].is_number()) << k;
  }
}

}  // namespace

TEST(HardCases, FrictionlessGrainsFlowSteadilyWithLessFriction) {
  ShearRunSpec s = spec(0.1, 300, 10.0);
  const nlohmann::json frictional = run_shear(s);
  s.friction = 0.0;
  const nlohmann::json frictionless = run_shear(s);
  expect_steady(frictionless);
  // frictionless disks: mu_eff -> ~0.1 as I -> 0 (Peyneau & Roux 2008, Phys. Rev. E 78,
  // 011307, in 3D) and rises with I; with mu_p = 0.5 it is ~0.38 here. Denser at equal I.
  std::printf("mu_eff at I = 0.1: %.3f frictionless, %.3f with mu = 0.5\n", value(frictionless, "mu_eff"),
              value(frictional, "mu_eff"));
  EXPECT_LT(value(frictionless, "mu_eff"), 0.3);
  EXPECT_GT(value(frictionless, "mu_eff"), 0.1);
  EXPECT_LT(value(frictionless, "mu_eff"), value(frictional, "mu_eff") - 0.1);
  EXPECT_GT(value(frictionless, "phi"), value(frictional, "phi"));
}

TEST(HardCases, ElasticFrictionalGrainsFlowSteadily) {
  // e = 1: only sliding friction dissipates, and it is enough for a steady state
  ShearRunSpec s = spec(0.1, 300, 10.0);
  s.restitution = 1.0;
  const nlohmann::json r = run_shear(s);
  expect_steady(r);
  EXPECT_LE(r["preparation"]["restitution"].get<double>(), 0.5);  // compressed with dissipation
}

TEST(HardCases, ElasticFrictionlessGrainsHeatUpWithoutASteadyState) {
  // nothing dissipates the work of the shear: the grains heat up and the cell dilates for ever
  // at fixed P, and the run must say so rather than report a steady state
  ShearRunSpec s = spec(0.1, 400, 20.0);
  s.restitution = 1.0;
  s.friction = 0.0;
  const nlohmann::json r = run_shear(s);
  const auto& d = r["steady_state"]["drift"];
  // The window's halves tell the drift apart in every realisation: phi falls and delta v grows
  // by 2.5-3.4 combined errors. That is below the drift test's kDriftZ = 4, which flags this run
  // only through F in about half the realisations (6 of 12 seeds, 400-1600 grains, 20-40 strain
  // units): a steady trend inflates the halves' own errors (docs/robustness.md).
  for (const char* k : {"phi", "dv_over_gd"}) EXPECT_GT(d["halves"][k]["z"].get<double>(), 2.0) << k << d.dump();
  EXPECT_LT(d["halves"]["phi"]["second_half"].get<double>(), d["halves"]["phi"]["first_half"].get<double>());
  EXPECT_GT(d["halves"]["dv_over_gd"]["second_half"].get<double>(),
            d["halves"]["dv_over_gd"]["first_half"].get<double>());
  EXPECT_NEAR(value(r, "sigma_yy_over_P"), 1.0, 0.05);  // the height control still holds P
}

TEST(HardCases, SizeRatioTenFlowsSteadily) {
  // diameters uniform in (1 - w, 1 + w) with (1 + w)/(1 - w) = 10; the time step follows the
  // smallest pair, the cell list the largest grain
  ShearRunSpec s = spec(0.1, 200, 6.0);
  s.polydispersity = 9.0 / 11.0;
  const nlohmann::json r = run_shear(s);
  expect_steady(r);
  EXPECT_LT(r["health"]["max_overlap_fraction"].get<double>(), 0.15);  // limit 0.25
  nlohmann::json prep;
  auto sim = prepare_shear(s, prep);
  sim->run_steps(2000);
  double d_min = INFINITY, d_max = 0.0;
  for (double rad : sim->particles().radius) {
    d_min = std::min(d_min, 2 * rad);
    d_max = std::max(d_max, 2 * rad);
  }
  EXPECT_GT(d_max / d_min, 8.0);
  VerletList brute;  // the list built with cells equals the brute-force one
  brute.build_brute_force(sim->particles(), sim->box(), s.skin);
  VerletList cells;
  cells.build(sim->particles(), sim->box(), s.skin, 2);
  EXPECT_EQ(cells.row_start, brute.row_start);
  EXPECT_EQ(cells.partner, brute.partner);
}

TEST(HardCases, TenGrainsShearAndTwoAreRefusedWithTheSmallestCount) {
  const nlohmann::json r = run_shear(spec(0.1, 10, 20.0));
  EXPECT_NEAR(value(r, "sigma_yy_over_P"), 1.0, 0.1);
  EXPECT_TRUE(std::isfinite(value(r, "F")));
  try {
    run_shear(spec(0.1, 2, 1.0));
    FAIL() << "two grains cannot fill a cell twice as wide as the pair reach";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("--N"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at least"), std::string::npos) << msg;
  }
}

TEST(HardCases, TheLeesEdwardsShiftAfterTenMillionStrainUnitsChangesNothing) {
  // the shift is advanced and wrapped every step, never computed from the total strain, so a
  // run at strain 1e7 follows the same trajectory as one at strain 0 with the same shift
  ShearRunSpec s = spec(0.1, 200, 1.0);
  nlohmann::json prep;
  auto a = prepare_shear(s, prep);
  auto b = prepare_shear(s, prep);
  const double ly = b->box().ly(), lx = b->box().lx();
  const double shift = std::fmod(1e7 * ly, lx);  // where 1e7 strain units leave the images
  a->set_shift(shift);
  b->set_shift(shift);
  b->set_time(b->time() + 1e7 / s.inertial_number, b->steps(), 1e7);
  a->refresh();
  b->refresh();
  a->run_steps(3000);
  b->run_steps(3000);
  EXPECT_EQ(a->particles().x, b->particles().x);
  EXPECT_EQ(a->particles().vx, b->particles().vx);
  // the strain clock itself is a running sum: at 1e7 each step may round by ulp(1e7)/2
  EXPECT_NEAR(b->strain() - 1e7, a->strain(), 3000 * 1e7 * 1.2e-16);
  EXPECT_GE(b->box().shift(), 0.0);
  EXPECT_LT(b->box().shift(), lx);
  EXPECT_EQ(check_health(*b, {}).problem, "");
}

TEST(HardCases, AWholeRunIsBitwiseTheSameForTheSameSeedOnOneOrTwoThreads) {
  ShearRunSpec s = spec(0.2, 300, 3.0);
  s.min_grains_per_thread = 1;  // threaded even at this size
  s.threads = 1;
  const nlohmann::json one = run_shear(s), again = run_shear(s);
  s.threads = 2;
  const nlohmann::json two = run_shear(s);
  for (const char* part : {"observables", "pdfs", "series", "psi"}) {
    EXPECT_EQ(one[part], again[part]) << part;
    EXPECT_EQ(one[part], two[part]) << part;
  }
  s.seed += 1;
  EXPECT_NE(run_shear(s)["observables"], one["observables"]);  // and a seed does change it
}

// The accepted range is the dense, rigid regime t_c < t_i < 1/gammadot of the paper's model
// (docs/robustness.md, "The accepted range"): beyond it the grid found no steady state or a
// blow-up, so such a state point is refused before it runs, with the reason.
TEST(HardCases, StatePointsOutsideTheDenseRigidRegimeAreRefusedWithTheReason) {
  auto refusal = [](double I, double K) {
    ShearRunSpec s;
    s.inertial_number = I;
    s.softness = K;
    try {
      s.validate();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(refusal(0.9, 1e-3), "");
  EXPECT_EQ(refusal(1.0, 1e-5), "");
  EXPECT_EQ(refusal(0.5, 1e-2), "");  // I sqrt(K) = 0.05
  EXPECT_NE(refusal(1.5, 1e-3).find("outside the dense regime"), std::string::npos);
  EXPECT_NE(refusal(10.0, 1e-5).find("--I: must be at most 1"), std::string::npos);
  EXPECT_NE(refusal(0.1, 0.1).find("rigid limit"), std::string::npos);
  EXPECT_NE(refusal(0.9, 1e-2).find("t_c gammadot = I sqrt(K) = 0.09"), std::string::npos);
  EXPECT_NE(refusal(0.0, 1e-3).find("--I: must be in (0, 1]"), std::string::npos);
}
