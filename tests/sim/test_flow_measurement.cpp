// The force sample of a hand-built static packing equals the hand-computed forces, and a run
// with a target error stops when it is reached.
#include <gtest/gtest.h>

#include <algorithm>

#include "grainflow/sim/flow_measurement.hpp"
#include "grainflow/sim/shear_run.hpp"

using namespace grainflow;

TEST(FlowMeasurement, ContactForcesOfAStaticPackingAreTheHandComputedOnes) {
  // A at (5, 5); B along n = (0.6, 0.8) with overlap 0.05; C along -x with overlap 0.03
  Particles p;
  p.resize(3);
  for (int i = 0; i < 3; ++i) p.set_disk(static_cast<std::size_t>(i), 0.5, 1.0);
  p.x = {5.0, 5.0 + 0.6 * 0.95, 4.03};
  p.y = {5.0, 5.0 + 0.8 * 0.95, 5.0};
  SimParams sp;
  sp.contact.softness = 1e-3;
  sp.control = CellControl::Fixed;
  sp.sort_every_builds = 0;
  Simulation sim(sp, p, LeesEdwardsBox(12.0, 12.0, 0.0));
  std::vector<double> fy = contact_forces_y(sim);
  std::sort(fy.begin(), fy.end());
  const double kn = sim.law().kn;
  // at rest: no dashpot, no spring; the force on A from B is -k_n delta n; along x, f_y = 0
  ASSERT_EQ(fy.size(), 2u);
  EXPECT_NEAR(fy[0], -kn * 0.05 * 0.8, 1e-9 * kn);
  EXPECT_NEAR(fy[1], 0.0, 1e-9 * kn);
  // the acceleration of B is its net force over its mass
  EXPECT_NEAR(sim.particles().fy[1] * sim.particles().inv_mass[1], kn * 0.05 * 0.8 * sim.particles().inv_mass[1],
              1e-9 * kn);
}

TEST(ShearRun, TargetErrorStopsTheRunWhenReached) {
  ShearRunSpec s;
  s.inertial_number = 0.3;
  s.n = 600;
  s.threads = 2;
  s.target_error = 0.05;
  s.min_strain = 2.0;
  s.max_strain = 40.0;
  const nlohmann::json r = run_shear(s);
  EXPECT_EQ(r["run_length"]["stopped_because"], "target_error reached");
  EXPECT_LT(r["run_length"]["worst_relative_error"].get<double>(), 0.05);
  EXPECT_LT(r["run_length"]["sheared_strain"].get<double>(), 40.0);
  for (const char* k : {"F", "dv_over_gd", "A", "Psi_gd"}) {
    const auto& e = r["observables"][k];
    EXPECT_LT(e["stderr"].get<double>() / e["value"].get<double>(), 0.05) << k;
  }
  // the readings the paper leaves open reach the record (sim/definition_sample.hpp)
  for (const char* k : {"F_once", "F_magnitude", "F_normal", "dv_local_over_gd"})
    EXPECT_TRUE(r["observables"][k]["value"].is_number()) << k;
  for (const char* k : {"measured_x_min_0.5", "measured_x_min_2", "modelled_x_min_1"})
    EXPECT_TRUE(r["beta_definitions"][k]["value"].is_number()) << k;
  // the force PDF integrates to one
  const auto& pdf = r["pdfs"]["abs_fy"]["linear"];
  double s1 = 0.0;
  for (std::size_t b = 0; b < pdf["density"].size(); ++b)
    s1 += pdf["density"][b].get<double>() * (pdf["edges"][b + 1].get<double>() - pdf["edges"][b].get<double>());
  EXPECT_NEAR(s1, 1.0, 1e-9);
}

// Issue 20: the homogeneity verdict and its thresholds (docs/model.md "Homogeneity").
TEST(FlowMeasurement, HomogeneityVerdictNamesEachFailedCriterion) {
  const std::vector<double> flat(10, -0.58), err(10, 0.01);
  EXPECT_TRUE(homogeneity_verdict(1.001, 0.002, flat, err)["homogeneous"].get<bool>());
  // the old scheme's I = 0.5 record: slope 0.893, deviation 0.05, boundary layers at -0.63
  std::vector<double> banded = {-0.63, -0.566, -0.548, -0.539, -0.552, -0.567, -0.574, -0.576, -0.595, -0.634};
  const nlohmann::json v = homogeneity_verdict(0.893, 0.05, banded, err);
  EXPECT_FALSE(v["homogeneous"].get<bool>());
  EXPECT_EQ(v["reasons"].size(), 3u) << v.dump();
  EXPECT_NEAR(v["sigma_xy_layer_variation"].get<double>(), 0.0966, 1e-3);
  // a large variation within its errors is noise, not a failed balance
  const std::vector<double> noisy(10, 0.2);
  EXPECT_TRUE(homogeneity_verdict(1.0, 0.01, banded, noisy)["homogeneous"].get<bool>());
}

TEST(ShearRun, EveryRecordCarriesItsHomogeneityAndAWarningWhenItFails) {
  ShearRunSpec s;
  s.inertial_number = 0.1;
  s.n = 300;
  s.strain = 3.0;
  s.seed = 3;
  const nlohmann::json r = run_shear(s);
  ASSERT_TRUE(r.contains("homogeneity"));
  EXPECT_EQ(r["layers"]["sigma_xy_over_P"].size(), kLayerBins);
  nlohmann::json bad = r;
  bad["homogeneity"] = homogeneity_verdict(0.8, 0.05, {}, {});
  bad["steady_state"]["drift"]["stationary"] = false;
  bad["steady_state"]["drift"]["halves"]["phi"]["z"] = 9.0;
  const std::string w = result_warning(bad);
  EXPECT_NE(w.find("not homogeneous: profile slope 0.800"), std::string::npos) << w;
  EXPECT_NE(w.find("not stationary"), std::string::npos) << w;
  EXPECT_NE(w.find("phi (z = 9.0)"), std::string::npos) << w;
}

// Issue 16: Psi has a target of its own, and a run stops only on errors it can trust.
TEST(ShearRun, PsiTargetOfItsOwnKeepsTheRunGoingToMaxStrain) {
  ShearRunSpec s;
  s.inertial_number = 0.3;
  s.n = 600;
  s.threads = 2;
  s.target_error = 0.05;      // met by F, dv and A within a few strain units (test above)
  s.target_error_psi = 1e-4;  // never met
  s.min_strain = 2.0;
  s.max_strain = 6.0;
  const nlohmann::json r = run_shear(s);
  EXPECT_EQ(r["run_length"]["stopped_because"], "max_strain reached");
  EXPECT_DOUBLE_EQ(r["run_length"]["target_error_psi"].get<double>(), 1e-4);
  EXPECT_NEAR(r["run_length"]["sheared_strain"].get<double>(), 6.0, 1e-3);
  EXPECT_EQ(run_parameters(s)["target_error_psi"], 1e-4);
  ShearRunSpec bad = s;
  bad.target_error_psi = 2.0;
  try {
    bad.validate();
    ADD_FAILURE() << "a Psi target of 2 was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--target-error-psi"), std::string::npos) << e.what();
  }
}

// The record says when the height control makes an error approximate (docs/model.md section 12):
// a steady window shorter than kMinControlTimes response times marks every error so, and phi,
// which is the height itself, counts its independent samples with at least the control's time.
TEST(FlowMeasurement, ErrorsTheHeightControlHasNotSampledAreMarkedApproximate) {
  auto run = [](double strain, double response_strain) {
    ShearRunSpec s;
    s.inertial_number = 0.1;
    s.n = 300;
    s.strain = strain;
    s.threads = 1;
    s.seed = 6;
    s.response_strain = response_strain;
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
  EXPECT_FALSE(long_run["phi"]["reliable"].get<bool>());     // ... the control's time says not
  EXPECT_EQ(long_run["phi"]["approximate_because"],
            "fewer than 20 independent samples when counted with the height control's response time");
}
