#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>

#include "grainflow/core/input_error.hpp"
#include "grainflow/run/shear_preparation.hpp"
#include "grainflow/sweep/sweep_spec.hpp"

using namespace grainflow;

namespace {
std::string error_of(const nlohmann::json& j) {
  try {
    parse_sweep(j, "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SweepSpec, ExpandsGridPointsAndSeedsIntoJobs) {
  const SweepSpec s = parse_sweep(nlohmann::json::parse(R"({"name": "t", "grid": {"I": [0.1, 0.2], "K": [1e-3]},
      "points": [{"I": 0.5, "K": 1e-4}], "run": {"N": 500, "strain": 2, "seeds": [1, 2]}})"),
                                  "test.json");
  ASSERT_EQ(s.jobs.size(), 6u);
  EXPECT_EQ(s.jobs[0].spec.n, 500u);
  EXPECT_EQ(s.jobs[0].spec.strain, 2.0);
  EXPECT_EQ(s.jobs[5].spec.softness, 1e-4);
  EXPECT_EQ(s.jobs[5].spec.seed, 2u);
  EXPECT_NE(s.jobs[0].key, s.jobs[1].key);
  // the cost model: a stiffer or slower point costs more
  EXPECT_GT(s.jobs[4].predicted_cost, s.jobs[0].predicted_cost * 0.1);
  EXPECT_GT(parse_sweep(nlohmann::json::parse(R"({"name": "a", "points": [{"I": 0.01, "K": 1e-3}]})"), "x")
                .jobs[0]
                .predicted_cost,
            parse_sweep(nlohmann::json::parse(R"({"name": "a", "points": [{"I": 0.1, "K": 1e-3}]})"), "x")
                .jobs[0]
                .predicted_cost);
}

TEST(SweepSpec, RefusesUnknownKeysOutOfRangeValuesAndDuplicates) {
  EXPECT_NE(
      error_of(nlohmann::json::parse(R"({"name": "t", "grid": {"I": [0.1], "K": [1e-3]}, "runn": {}})")).find("runn"),
      std::string::npos);
  EXPECT_NE(error_of(nlohmann::json::parse(R"({"name": "t", "grid": {"I": [0.1], "K": [1e-3]}, "run": {"NN": 3}})"))
                .find("run.NN"),
            std::string::npos);
  const std::string range = error_of(nlohmann::json::parse(R"({"name": "t", "grid": {"I": [-0.1], "K": [1e-3]}})"));
  EXPECT_NE(range.find("--I"), std::string::npos) << range;
  EXPECT_NE(range.find("(0, 1]"), std::string::npos) << range;  // the dense regime (docs/robustness.md)
  EXPECT_NE(
      error_of(nlohmann::json::parse(R"({"name": "t", "grid": {"I": [0.1, 0.1], "K": [1e-3]}})")).find("duplicate"),
      std::string::npos);
  EXPECT_NE(error_of(nlohmann::json::parse(R"({"name": "t"})")).find("no state point"), std::string::npos);
  const std::string cap = error_of(nlohmann::json::parse(
      R"({"name": "t", "grid": {"I": [0.01], "K": [1e-3]}, "run": {"pressure_response_max_time": -1}})"));
  EXPECT_NE(cap.find("--pressure-response-max-time"), std::string::npos) << cap;
  EXPECT_NE(error_of(nlohmann::json::parse(R"({"grid": {"I": [0.1], "K": [1e-3]}})")).find("name"), std::string::npos);
}

TEST(SweepSpec, APointsOwnRunSettingsReplaceTheSweepsForThatPointOnly) {
  const SweepSpec s = parse_sweep(nlohmann::json::parse(R"({"name": "t", "grid": {"I": [0.1], "K": [1e-3]},
      "points": [{"I": 0.5, "K": 1e-3, "run": {"max_strain": 60, "seeds": [3]}}],
      "run": {"N": 500, "target_error": 0.01, "max_strain": 15, "seeds": [1, 2]}})"),
                                  "test.json");
  ASSERT_EQ(s.jobs.size(), 3u);  // the grid's point with seeds 1 and 2, the listed one with seed 3
  EXPECT_EQ(s.jobs[0].spec.max_strain, 15.0);
  EXPECT_EQ(s.jobs[2].spec.max_strain, 60.0);
  EXPECT_EQ(s.jobs[2].spec.seed, 3u);
  EXPECT_EQ(s.jobs[2].spec.n, 500u);  // what the point does not name is the sweep's
  EXPECT_EQ(s.jobs[2].spec.target_error, 0.01);
  // 60 strain units cost (FIRE's preparation, 10 t_i at 2.5x the run's step, + 120 t_i of shear) / (the same + 30): 3.6x the 15 at I = 0.5
  EXPECT_GT(s.jobs[2].predicted_cost, 2.5 * parse_sweep(nlohmann::json::parse(R"({"name": "t",
      "points": [{"I": 0.5, "K": 1e-3}], "run": {"N": 500, "target_error": 0.01, "max_strain": 15}})"),
                                                        "x")
                                                .jobs[0]
                                                .predicted_cost);
  // its keys are checked like the sweep's, and named by where they are
  const std::string bad =
      error_of(nlohmann::json::parse(R"({"name": "t", "points": [{"I": 0.5, "K": 1e-3, "run": {"max_strian": 60}}]})"));
  EXPECT_NE(bad.find("points[0].run.max_strian"), std::string::npos) << bad;
  const std::string range =
      error_of(nlohmann::json::parse(R"({"name": "t", "points": [{"I": 0.5, "K": 1e-3, "run": {"N": 1}}]})"));
  EXPECT_NE(range.find("points[0].run.N"), std::string::npos) << range;
  // one state point and seed twice is refused even with other run settings: its two records
  // would be averaged as two seeds
  const std::string twice = error_of(nlohmann::json::parse(R"({"name": "t", "grid": {"I": [0.5], "K": [1e-3]},
      "points": [{"I": 0.5, "K": 1e-3, "run": {"strain": 60}}]})"));
  EXPECT_NE(twice.find("duplicate state point"), std::string::npos) << twice;
}

// A sweep that names no skin gets each state point's (skin_for): the 0.2 of every earlier record
// up to I = 0.1 at K = 1e-3 and n_c = 20, wider where the shear spends the skin in a few steps,
// narrower again at a stiffer step (smaller K, larger n_c); a skin given is kept, and is the key.
TEST(SweepSpec, ASkinNotGivenIsChosenByTheStatePoint) {
  const SweepSpec s = parse_sweep(nlohmann::json::parse(R"({"name": "t", "grid": {"I": [0.001, 0.1, 0.3, 0.9], "K": [1e-3]},
      "points": [{"I": 0.9, "K": 1e-4}, {"I": 0.5, "K": 1e-3, "run": {"skin": 0.2}}], "run": {"N": 1000, "nc": 20}})"),
                                  "test.json");
  ASSERT_EQ(s.jobs.size(), 6u);
  // exactly the decimals: the skin is in the record's key, which "--skin 0.3" must find
  EXPECT_EQ(s.jobs[0].spec.skin, 0.2);   // I = 0.001: 0.05 by the balance, never below 0.2
  EXPECT_EQ(s.jobs[1].spec.skin, 0.2);   // I = 0.1: 0.22
  EXPECT_EQ(s.jobs[2].spec.skin, 0.3);   // I = 0.3: 0.31
  EXPECT_EQ(s.jobs[3].spec.skin, 0.45);  // I = 0.9: 0.43, near the 0.4-0.5 measured best
  EXPECT_EQ(s.jobs[4].spec.skin, 0.25);  // K = 1e-4: the step is sqrt(10) shorter
  EXPECT_EQ(s.jobs[5].spec.skin, 0.2);   // given
  EXPECT_NE(s.jobs[2].key.find("\"skin\":0.3,"), std::string::npos) << s.jobs[2].key;
  EXPECT_NE(s.jobs[3].key.find("\"skin\":0.45"), std::string::npos) << s.jobs[3].key;
  ShearRunSpec at_nc50;
  at_nc50.inertial_number = 0.9;
  at_nc50.steps_per_collision = 50;
  EXPECT_EQ(skin_for(at_nc50), 0.25);  // 0.27: the step is 2.5x shorter
  ShearRunSpec small = at_nc50;
  small.steps_per_collision = 20;
  small.n = 12;  // a cell too small for a reach of 2 x (1.2 + 0.45): 0.2
  EXPECT_EQ(skin_for(small), 0.2);
}

TEST(SweepSpec, MalformedJsonNamesLineAndColumn) {
  const std::string path = testing::TempDir() + "/bad_sweep.json";
  std::ofstream(path) << "{\n  \"name\": \"t\",\n  \"grid\": {\"I\": [0.1,, 0.2]}\n}\n";
  try {
    load_sweep(path);
    FAIL() << "accepted malformed JSON";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(SweepSpec, ShippedSweepsAreValid) {
  for (const char* name : {"smoke", "quick", "paper"}) {
    const SweepSpec s = load_sweep(std::string(GRAINFLOW_SOURCE_DIR) + "/sweeps/" + name + ".json");
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.jobs.empty());
  }
  EXPECT_EQ(load_sweep(std::string(GRAINFLOW_SOURCE_DIR) + "/sweeps/paper.json").jobs.size(), 30u);
  EXPECT_GE(load_sweep(std::string(GRAINFLOW_SOURCE_DIR) + "/sweeps/smoke.json").jobs.size(), 4u);
  // and every study's specification (a name with a '.' in it, for one, is refused)
  std::size_t studies = 0;
  for (const auto& f :
       std::filesystem::directory_iterator(std::string(GRAINFLOW_SOURCE_DIR) + "/sweeps/reproduction")) {
    if (f.path().extension() != ".json") continue;
    EXPECT_NO_THROW(EXPECT_FALSE(load_sweep(f.path().string()).jobs.empty())) << f.path();
    ++studies;
  }
  EXPECT_GE(studies, 12u);
}

// Issue 32's cost model for a FIRE preparation: within 30% of the steps a preparation takes, at
// two N and two K (docs/performance.md "Large cells" has them to 10^6 and K = 1e-5). Not at
// N = 1000 and K = 1e-4: there the model is 35% short in one build's trajectory and within 30% in
// another's (how long the creep lasts is chaotic, and the builds' rounding differs), so no bound
// there would hold on every machine.
TEST(SweepSpec, TheCostModelPredictsAFirePreparationWithin30Percent) {
  for (const auto& [n, K] : {std::pair<std::size_t, double>{1000, 1e-3}, {3000, 1e-3}, {1000, 1e-2}}) {
    ShearRunSpec s;
    s.n = n;
    s.softness = K;
    s.preparation = PreparationMethod::Fire;
    nlohmann::json prep;
    prepare_shear(s, prep, {});
    ASSERT_TRUE(prep.at("converged").get<bool>()) << n << " " << K;
    const double predicted = predicted_preparation_steps(s), took = prep.at("steps").get<double>();
    EXPECT_NEAR(predicted / took, 1.0, 0.3) << "N = " << n << ", K = " << K << ": predicted " << predicted
                                            << ", took " << took;
  }
}
