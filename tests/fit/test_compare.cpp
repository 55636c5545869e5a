#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "grainflow/fit/compare.hpp"

using namespace grainflow;

namespace {
// the committed reference of the quick grid: 18 records of 1000 grains
const nlohmann::json& reference() {
  static const nlohmann::json db = [] {
    std::ifstream in(std::string(GRAINFLOW_SOURCE_DIR) + "/results/reference/quick.json");
    return nlohmann::json::parse(in);
  }();
  return db;
}
// the reference with one observable of one state point moved by `shift` of its standard error
nlohmann::json moved(const std::string& observable, double I, double K, double shift) {
  nlohmann::json db = reference();
  for (auto& r : db["records"])
    if (r["parameters"]["I"] == I && r["parameters"]["K"] == K) {
      auto& o = r["result"]["observables"][observable];
      o["value"] = o["value"].get<double>() + shift * o["stderr"].get<double>();
    }
  return db;
}
}  // namespace

TEST(Compare, ADatabaseAgreesWithItselfWithEveryZZero) {
  const nlohmann::json c = compare_databases(reference(), reference());
  EXPECT_TRUE(c["agree"].get<bool>()) << c["verdict"];
  EXPECT_EQ(c["points"]["common"].get<std::size_t>(), 18u);
  for (const auto& o : c["observables"]) EXPECT_EQ(o["max_abs_z"].get<double>(), 0.0);
  EXPECT_GT(c["laws"].size(), 10u);
  for (const auto& l : c["laws"]) EXPECT_TRUE(l["overlap"].get<bool>()) << l.dump();
  EXPECT_EQ(c["verdict"].get<std::string>().rfind("agree within errors: 18 state points", 0), 0u) << c["verdict"];
  EXPECT_TRUE(c["settings_differ"].empty());
}

TEST(Compare, AMovedPointIsNamedWithItsZ) {
  // F at (0.1, 1e-3) moved by 10 of its standard errors: z = 10 / sqrt(2) = 7.07
  const nlohmann::json c = compare_databases(reference(), moved("F", 0.1, 1e-3, 10.0));
  EXPECT_FALSE(c["agree"].get<bool>());
  ASSERT_EQ(c["beyond"].size(), 1u) << c["beyond"].dump();
  EXPECT_EQ(c["beyond"][0]["observable"], "F");
  EXPECT_NEAR(c["beyond"][0]["z"].get<double>(), 10.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NE(c["verdict"].get<std::string>().find("F at I=0.1 K=0.001: z = 7.1"), std::string::npos) << c["verdict"];
  // within the limit: listed nowhere, and the verdict is agreement
  const nlohmann::json small = compare_databases(reference(), moved("F", 0.1, 1e-3, 3.0));
  EXPECT_TRUE(small["beyond"].empty());
  EXPECT_NEAR(small["observables"]["F"]["max_abs_z"].get<double>(), 3.0 / std::sqrt(2.0), 1e-9);
  // each common point's deviation in percent beside its z (issue 16: what the quick grid costs)
  for (const auto& row : c["by_point"]) {
    const auto& f = row["observables"]["F"];
    if (row["I"] == 0.1 && row["K"] == 1e-3) {
      EXPECT_NEAR(f["z"].get<double>(), 10.0 / std::sqrt(2.0), 1e-9);
      EXPECT_NEAR(f["deviation_percent"].get<double>(),
                  100.0 * (f["b"].get<double>() - f["a"].get<double>()) / f["a"].get<double>(), 1e-12);
      EXPECT_GT(f["deviation_percent"].get<double>(), 0.0);
    } else {
      EXPECT_EQ(f["deviation_percent"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(c["by_point"].size(), 18u);
  EXPECT_NE(compare_report(c, "a", "b").find("per state point"), std::string::npos);
}

TEST(Compare, AnObservableMovedEverywhereFailsOnItsRmsAndItsLaws) {
  nlohmann::json b = reference();
  for (auto& r : b["records"]) {
    auto& o = r["result"]["observables"]["dv_over_gd"];
    if (!o["value"].is_null()) o["value"] = o["value"].get<double>() * 1.3;  // 30% up: many standard errors
  }
  const nlohmann::json c = compare_databases(reference(), b);
  EXPECT_FALSE(c["agree"].get<bool>());
  EXPECT_GT(c["observables"]["dv_over_gd"]["rms_z"].get<double>(), 2.0);
  bool c_v_apart = false;
  for (const auto& l : c["laws"])
    if (l["law"] == "velocity" && l["parameter"] == "c_v") c_v_apart = !l["overlap"].get<bool>();
  EXPECT_TRUE(c_v_apart) << "the prefactor of delta v moved 30% and its intervals still overlap";
  EXPECT_NE(c["verdict"].get<std::string>().find("dv_over_gd: rms z"), std::string::npos) << c["verdict"];
}

TEST(Compare, PointsInOneOnlyAndDifferentSettingsAreReported) {
  nlohmann::json b = reference();
  b["records"].erase(b["records"].begin());
  for (auto& r : b["records"]) r["parameters"]["nc"] = 50;
  const nlohmann::json c = compare_databases(reference(), b);
  EXPECT_EQ(c["points"]["common"].get<std::size_t>(), 17u);
  EXPECT_EQ(c["points"]["only_a"].size(), 1u);
  ASSERT_EQ(c["settings_differ"].size(), 1u);
  EXPECT_EQ(c["settings_differ"][0]["setting"], "nc");
  const std::string text = compare_report(c, "a.json", "b.json");
  EXPECT_NE(text.find("settings differ: nc = 20 in A, 50 in B"), std::string::npos) << text;
  EXPECT_NE(text.find("(1 only in A, 0 only in B)"), std::string::npos) << text;
  EXPECT_NE(text.find("\nverdict: "), std::string::npos);
}

TEST(Compare, NothingInCommonIsNoAgreement) {
  const nlohmann::json empty = {{"schema", "grainflow.db/1"}, {"records", nlohmann::json::object()}};
  const nlohmann::json c = compare_databases(reference(), empty);
  EXPECT_FALSE(c["agree"].get<bool>());
  EXPECT_EQ(c["verdict"], "nothing to compare: no state point is completed in both");
}

// An rms z is judged against 1.25 times what n right z's exceed with probability rms_false_alarm:
// 1.95 at each of 18 points differs (1.25 x 1.533 = 1.92), as a fixed bound of 2 would not see;
// at one point the bound is 1.25 times the two-sided normal quantile 3.29, not 2.
TEST(Compare, TheRmsBoundFollowsTheNumberOfPoints) {
  nlohmann::json b = reference();
  for (auto& r : b["records"]) {
    auto& o = r["result"]["observables"]["mu_eff"];
    if (!o["value"].is_null()) o["value"] = o["value"].get<double>() + 1.95 * std::sqrt(2.0) * o["stderr"].get<double>();
  }
  const nlohmann::json c = compare_databases(reference(), b);
  const auto& mu = c["observables"]["mu_eff"];
  EXPECT_NEAR(mu["rms_z"].get<double>(), 1.95, 1e-9);
  EXPECT_NEAR(mu["rms_limit"].get<double>(), 1.25 * 1.5332, 1e-3);
  EXPECT_NE(c["verdict"].get<std::string>().find("mu_eff: rms z 1.95 over 18 points (bound 1.92)"), std::string::npos)
      << c["verdict"];
  CompareOptions fixed;
  fixed.rms_limit = 2.0;
  const nlohmann::json f = compare_databases(reference(), b, fixed);
  EXPECT_EQ(f["verdict"].get<std::string>().find("mu_eff: rms z"), std::string::npos) << f["verdict"];

  // one state point: z = 3.5 is within the bound 1.25 x 3.29
  auto only = [](nlohmann::json db) {
    for (auto it = db["records"].begin(); it != db["records"].end();)
      it = (*it)["parameters"]["I"] == 0.1 && (*it)["parameters"]["K"] == 1e-3 ? std::next(it) : db["records"].erase(it);
    return db;
  };
  const nlohmann::json one = compare_databases(only(reference()), only(moved("F", 0.1, 1e-3, 3.5 * std::sqrt(2.0))));
  ASSERT_EQ(one["observables"]["F"]["n"].get<int>(), 1);
  EXPECT_NEAR(one["observables"]["F"]["rms_z"].get<double>(), 3.5, 1e-9);
  EXPECT_NEAR(one["observables"]["F"]["rms_limit"].get<double>(), 1.25 * 3.2905, 1e-3);
  EXPECT_EQ(one["verdict"].get<std::string>().find("F: rms z"), std::string::npos) << one["verdict"];
}
