// A run from start to record: a target error stops it when reached (and Psi's target of its
// own keeps it going), every record carries its homogeneity, and a record of schema
// grainflow.run/2 holds its parameters once, with what follows from them apart.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "grainflow/run/profile_layers.hpp"
#include "grainflow/run/shear_run.hpp"

using namespace grainflow;

namespace {
// the contact lines of a snapshot's contacts file (its first line counts them)
std::size_t snapshot_contacts(const std::string& path) {
  std::ifstream in(path + ".contacts.xyz");
  std::size_t declared = 0, lines = 0;
  in >> declared;
  for (std::string line; std::getline(in, line);) lines += line.rfind("C ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(lines, declared);
  return lines;
}
}  // namespace

TEST(ShearRun, TargetErrorStopsTheRunWhenReached) {
  ShearRunSpec s;
  s.inertial_number = 0.3;
  s.n = 600;
  s.threads = 2;
  s.target_error = 0.05;
  s.min_strain = 2.0;
  s.max_strain = 40.0;
  // the snapshot after the run reads the pair forces of the step the target stopped it on
  s.snapshot = (std::filesystem::temp_directory_path() / "grainflow_target_snapshot.xyz").string();
  const nlohmann::json r = run_shear(s);
  EXPECT_GT(snapshot_contacts(s.snapshot), 100u);  // 261: Z is about 0.9 at I = 0.3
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

TEST(ShearRun, ASnapshotAfterTheLastStepHasItsContactForces) {
  ShearRunSpec s;
  s.inertial_number = 0.1;
  s.n = 300;
  s.strain = 1.013;  // its last step is not a sample's
  s.snapshot = (std::filesystem::temp_directory_path() / "grainflow_last_snapshot.xyz").string();
  const nlohmann::json r = run_shear(s);
  const std::size_t n = snapshot_contacts(s.snapshot);
  EXPECT_GT(n, 150u);  // about 1.5 touching pairs a grain
  EXPECT_LT(n, 600u);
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

TEST(ShearRun, ARecordHoldsItsParametersOnceAndWhatFollowsFromThemApart) {
  ShearRunSpec s;
  s.inertial_number = 0.2;
  s.n = 200;
  s.strain = 0.5;
  s.threads = 1;
  s.response_time_max = 2.0;
  const nlohmann::json r = run_shear(s);
  EXPECT_EQ(r["schema"], "grainflow.run/2");
  EXPECT_EQ(r["parameters"], run_parameters(s));
  const nlohmann::json& d = r["derived"];
  EXPECT_DOUBLE_EQ(d["shear_rate"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(d["pressure_response_time"].get<double>(), 2.0);  // 1 strain unit = 5 t_i, capped at 2
  EXPECT_DOUBLE_EQ(d["kn"].get<double>(), 1.0 / s.softness);         // K = P d / k_n, P = d = 1
  EXPECT_GT(d["dt"].get<double>(), 0.0);
  for (const char* k :
       {"observables", "series", "psi", "pdfs", "velocity_profile", "layers", "homogeneity", "beta_definitions",
        "steady_state", "run_length", "health", "preparation", "provenance", "cell_ringing"})
    EXPECT_TRUE(r.contains(k)) << k;
  // the ringing's block reads psi's own, written by the run (not computed from the curve)
  EXPECT_TRUE(r["psi"].contains("ringing"));
  if (r["cell_ringing"].value("found", false)) {
    EXPECT_EQ(r["cell_ringing"]["from"], "psi.ringing");
  }
}
