// The fitting tool on synthetic databases made from known laws with noise: it recovers the
// parameters inside its intervals, and a database too small for a law says so.
#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/core/random.hpp"
#include "grainflow/fit/least_squares.hpp"
#include "grainflow/fit/paper_laws.hpp"

using namespace grainflow;

namespace {
double gaussian(Random& r) {
  const double u1 = 1.0 - r.uniform(), u2 = r.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// records on a grid, each observable value = law * (1 + rel * noise), stderr = rel * value
nlohmann::json synthetic_database(double rel, std::uint64_t seed, bool only_one_point = false) {
  Random rng(seed);
  nlohmann::json db = {{"schema", "grainflow.db/1"}, {"records", nlohmann::json::object()}};
  int k = 0;
  for (double I : {0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 0.9})
    for (double K : {1e-5, 1e-4, 1e-3}) {
      if (only_one_point && k > 0) break;
      const double A = 1.7 * std::pow(K, -0.25) * std::pow(I, 0.75);  // da/(d gd^2) = 1.7 K^-1/4 I^-5/4
      const double dv = 0.5 * std::pow(I, -0.5), psi = 0.35 * std::pow(I, 0.5);
      const double F = 1.0 + 2.5 * std::pow(K, -0.25) * std::pow(I, 0.75);
      auto est = [&](double v) {
        const double noisy = v * (1.0 + rel * gaussian(rng));
        return nlohmann::json{{"value", noisy}, {"stderr", rel * v}};
      };
      nlohmann::json obs = {{"da_over_dgd2", est(A / (I * I))},
                            {"A", est(A)},
                            {"dv_over_gd", est(dv)},
                            {"Psi_gd", est(psi)},
                            {"F", est(F)},
                            {"beta", est(1.4)}};
      db["records"][std::to_string(k++)] = {{"status", "completed"},
                                            {"parameters", {{"I", I}, {"K", K}, {"seed", 1}}},
                                            {"result", {{"observables", obs}}}};
    }
  db["records"]["failed"] = {{"status", "failed"}, {"parameters", {{"I", 0.5}, {"K", 1e-3}, {"seed", 1}}}};
  return db;
}

// a copy of record `key` under another seed, its F wildly wrong (1000): a record the fit must
// leave out, or it moves alpha
nlohmann::json wild_copy(const nlohmann::json& db, const char* key, int seed) {
  nlohmann::json r = db["records"][key];
  r["parameters"]["seed"] = seed;
  r["result"]["observables"]["F"]["value"] = 1e3;
  return r;
}

void expect_inside(const nlohmann::json& p, double truth, const char* name) {
  ASSERT_FALSE(p.is_null()) << name;
  EXPECT_LE(p["ci95_low"].get<double>(), truth) << name << " " << p.dump();
  EXPECT_GE(p["ci95_high"].get<double>(), truth) << name << " " << p.dump();
}
}  // namespace

TEST(PaperLaws, RecoversKnownExponentsAndAlphaInsideTheirIntervals) {
  const nlohmann::json fit = fit_paper_laws(synthetic_database(0.02, 7), 200);
  expect_inside(fit["alpha"], 2.5, "alpha");
  expect_inside(fit["n_aK"], -0.25, "n_aK");
  expect_inside(fit["n_aI"], -1.25, "n_aI");
  expect_inside(fit["c_v"], 0.5, "c_v");
  expect_inside(fit["n_v"], -0.5, "n_v");
  expect_inside(fit["c_Psi"], 0.35, "c_Psi");
  expect_inside(fit["n_Psi"], 0.5, "n_Psi");
  expect_inside(fit["beta"], 1.4, "beta");
  // intervals are tight for 2% noise on 21 points
  EXPECT_LT(fit["n_aI"]["ci95_high"].get<double>() - fit["n_aI"]["ci95_low"].get<double>(), 0.05);
  // the failed record is listed with its reason; the paper's mechanism: F - 1 = s A with s = 2.5/1.7
  EXPECT_EQ(fit["records_left_out"].size(), 1u);
  EXPECT_NEAR(fit["laws"]["force_acceleration"]["parameters"]["s"]["value"].get<double>(), 2.5 / 1.7, 0.05);
  EXPECT_NEAR(fit["laws"]["velocity_K"]["parameters"]["m_vK"]["value"].get<double>(), 0.0, 0.02);
}

TEST(PaperLaws, TooFewPointsGiveAMessageNotANumber) {
  const nlohmann::json fit = fit_paper_laws(synthetic_database(0.02, 3, true), 50);
  EXPECT_TRUE(fit["n_aK"].is_null());
  EXPECT_NE(fit["laws"]["acceleration"]["message"].get<std::string>().find("at least"), std::string::npos);
  EXPECT_FALSE(fit_table(fit).empty());
}

TEST(LeastSquares, CovarianceMatchesTheScatterOfRepeatedFits) {
  // y = 2 + 3 x with sigma = 0.1: the spread of the slope over many noisy draws equals the
  // reported standard error
  Random rng(5);
  const int n = 20;
  Eigen::MatrixXd X(n, 2);
  for (int k = 0; k < n; ++k) X.row(k) << 1.0, k / 10.0;
  double s1 = 0, s2 = 0, se = 0;
  const int draws = 2000;
  for (int d = 0; d < draws; ++d) {
    Eigen::VectorXd y(n), s = Eigen::VectorXd::Constant(n, 0.1);
    for (int k = 0; k < n; ++k) y(k) = 2 + 3 * X(k, 1) + 0.1 * gaussian(rng);
    LinearFit f = weighted_least_squares(X, y, s);
    f.covariance /= std::max(1.0, f.reduced_chi2());  // the unscaled covariance of known errors
    s1 += f.beta(1);
    s2 += f.beta(1) * f.beta(1);
    se += std::sqrt(f.covariance(1, 1));
  }
  const double spread = std::sqrt(s2 / draws - (s1 / draws) * (s1 / draws));
  EXPECT_NEAR(spread / (se / draws), 1.0, 0.06);
  EXPECT_NEAR(student_t95(1), 12.706, 1e-3);
  EXPECT_NEAR(student_t95(1000), 1.962, 1e-3);
}

TEST(PaperLaws, IntervalsCoverTheTruthInAtLeast90Of100Seeds) {
  int covered[5] = {0, 0, 0, 0, 0};
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const nlohmann::json fit = fit_paper_laws(synthetic_database(0.03, 1000 + seed), 0);
    auto inside = [&](const char* k, double truth) {
      return fit[k]["ci95_low"].get<double>() <= truth && truth <= fit[k]["ci95_high"].get<double>();
    };
    covered[0] += inside("alpha", 2.5);
    covered[1] += inside("n_aK", -0.25);
    covered[2] += inside("n_aI", -1.25);
    covered[3] += inside("n_v", -0.5);
    covered[4] += inside("n_Psi", 0.5);
  }
  for (int c : covered) EXPECT_GE(c, 90);
}

TEST(PaperLaws, OneSoftnessOnlyCannotFixTheKExponent) {
  nlohmann::json db = synthetic_database(0.02, 9);
  nlohmann::json one_k = {{"schema", "grainflow.db/1"}, {"records", nlohmann::json::object()}};
  for (auto& [key, r] : db["records"].items())
    if (r["parameters"]["K"] == 1e-3) one_k["records"][key] = r;
  const nlohmann::json fit = fit_paper_laws(one_k, 0);
  EXPECT_TRUE(fit["n_aK"].is_null());
  EXPECT_NE(fit["laws"]["acceleration"]["message"].get<std::string>().find("distinct"), std::string::npos)
      << fit["laws"]["acceleration"].dump();
  EXPECT_FALSE(fit["n_v"].is_null());  // the I-only laws still fit
  const std::string table = fit_table(fit);
  EXPECT_NE(table.find("not fitted"), std::string::npos);
}

TEST(PaperLaws, ARunWithoutASteadyStateIsLeftOutWithItsReason) {
  nlohmann::json db = synthetic_database(0.02, 7);
  const nlohmann::json before = fit_paper_laws(db, 0);
  // a wildly wrong record, flagged as drifting: it must not move the fit
  nlohmann::json bad = wild_copy(db, "0", 2);
  bad["result"]["steady_state"] = {{"drift", {{"stationary", false}}}};
  db["records"]["drifting"] = bad;
  const nlohmann::json after = fit_paper_laws(db, 0);
  EXPECT_EQ(after["alpha"]["value"], before["alpha"]["value"]);
  ASSERT_EQ(after["records_left_out"].size(), 2u);
  bool named = false;
  for (const auto& r : after["records_left_out"]) named = named || r["reason"] == "no steady state (drift)";
  EXPECT_TRUE(named) << after["records_left_out"].dump();
}

// Issue 20: a record whose flow is not homogeneous tests no law either: by its verdict, or (a
// record older than the verdict) by its velocity profile; the table lists what was left out.
TEST(PaperLaws, ARecordThatIsNotHomogeneousIsLeftOutAndListed) {
  nlohmann::json db = synthetic_database(0.02, 7);
  const nlohmann::json before = fit_paper_laws(db, 0);
  nlohmann::json banded = wild_copy(db, "0", 2);
  banded["result"]["homogeneity"] = {{"homogeneous", false}, {"reasons", {"profile slope 0.893 x gammadot"}}};
  db["records"]["banded"] = banded;
  nlohmann::json old = wild_copy(db, "1", 3);
  old["result"]["velocity_profile"] = {{"slope_over_gd", 0.896}, {"max_deviation_over_gd_ly", 0.0185}};
  db["records"]["old"] = old;
  nlohmann::json fine = db["records"]["2"];  // a homogeneous old record stays in
  fine["result"]["velocity_profile"] = {{"slope_over_gd", 1.01}, {"max_deviation_over_gd_ly", 0.01}};
  db["records"]["2"] = fine;
  const nlohmann::json after = fit_paper_laws(db, 0);
  EXPECT_EQ(after["alpha"]["value"], before["alpha"]["value"]);
  ASSERT_EQ(after["records_left_out"].size(), 3u);  // and the failed run
  int named = 0;
  for (const auto& r : after["records_left_out"])
    named += r["reason"].get<std::string>().rfind("not homogeneous:", 0) == 0 ? 1 : 0;
  EXPECT_EQ(named, 2) << after["records_left_out"].dump();
  const std::string table = fit_table(after);
  EXPECT_NE(table.find("records left out of every law (3)"), std::string::npos) << table;
  EXPECT_NE(table.find("profile slope 0.896"), std::string::npos) << table;
}

// Issue 33: a record whose cell the finite-size verdict calls too small is listed; the fit keeps
// it unless asked to leave it out (the `fit` command's default), and then it cannot move the fit.
TEST(PaperLaws, ACellTooSmallIsListedAndLeftOutOnlyWhenAsked) {
  nlohmann::json db = synthetic_database(0.02, 7);
  const nlohmann::json before = fit_paper_laws(db, 0);
  nlohmann::json small = wild_copy(db, "0", 2);
  small["result"]["finite_size"] = {{"verdict", "too_small"}, {"long_wave_share", 0.6}};
  db["records"]["small"] = small;
  nlohmann::json undecided = db["records"]["1"];  // only too_small is acted on
  undecided["result"]["finite_size"] = {{"verdict", "undecided"}, {"long_wave_share", 0.15}};
  db["records"]["1"] = undecided;

  const nlohmann::json kept = fit_paper_laws(db, 0);
  ASSERT_EQ(kept["small_cells"].size(), 1u);
  EXPECT_EQ(kept["small_cells"][0]["seed"], 2);
  EXPECT_NE(kept["alpha"]["value"], before["alpha"]["value"]);  // F = 1000 was fitted
  EXPECT_NE(fit_table(kept).find("1 records fitted in cells the finite-size verdict calls too small"), std::string::npos);

  const nlohmann::json left = fit_paper_laws(db, 0, 1, true);
  EXPECT_EQ(left["alpha"]["value"], before["alpha"]["value"]);
  ASSERT_EQ(left["records_left_out"].size(), 2u);  // and the failed run
  bool named = false;
  for (const auto& r : left["records_left_out"])
    named = named || r["reason"].get<std::string>().rfind("cell too small: the longest wavelengths hold 0.60", 0) == 0;
  EXPECT_TRUE(named) << left["records_left_out"].dump();
}
