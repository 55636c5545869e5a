// Local exponents: exact on a power law, combined over seeds, with intervals from the errors.
#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/fit/local_exponents.hpp"

using namespace grainflow;

TEST(LocalExponents, ArePowerLawExponentsWithIntervalsFromTheTwoPointsErrors) {
  // y = 2 I^-1/2 K^0.1 with a 1% error everywhere; a curved branch at K = 1e-3 above I = 0.1
  std::vector<MeasuredPoint> pts;
  for (double K : {1e-4, 1e-3})
    for (double I : {0.01, 0.1, 1.0}) {
      double y = 2.0 * std::pow(I, -0.5) * std::pow(K, 0.1);
      if (K == 1e-3 && I == 1.0) y *= std::pow(10.0, 0.2);  // the exponent is -0.3 there
      pts.push_back({I, K, y, 0.01 * y});
    }
  const nlohmann::json l = local_exponents(pts, -0.5, nullptr);
  ASSERT_EQ(l["along_I"].size(), 4u);
  ASSERT_EQ(l["along_K"].size(), 3u);
  const double half = 1.96 * std::sqrt(2.0) * 0.01 / std::log(10.0);  // both ends 1%, one decade
  for (const auto& e : l["along_I"]) {
    const bool curved = e["K"] == 1e-3 && e["from"] == 0.1;
    EXPECT_NEAR(e["exponent"].get<double>(), curved ? -0.3 : -0.5, 1e-12) << e.dump();
    EXPECT_NEAR(e["ci95_high"].get<double>() - e["exponent"].get<double>(), half, 1e-12);
    EXPECT_EQ(e["paper"], -0.5);
  }
  EXPECT_NEAR(l["along_K"][0]["exponent"].get<double>(), 0.1, 1e-12);
  EXPECT_TRUE(l["along_K"][0]["paper"].is_null());
}

TEST(LocalExponents, SeedsAtOnePointAreCombinedByInverseVarianceAndBadValuesLeftOut) {
  // two seeds at I = 0.1 (values 1 and 2, errors 0.1 and 0.2): mean (100 + 50) / (100 + 25) = 1.2
  const std::vector<MeasuredPoint> pts = {{0.1, 1e-3, 1.0, 0.1},
                                          {0.1, 1e-3, 2.0, 0.2},
                                          {1.0, 1e-3, 1.2 * 10.0, 0.1},
                                          {0.5, 1e-3, -1.0, 0.1},  // not positive: left out
                                          {0.7, 1e-3, 3.0, 0.0}};  // no error: left out
  const nlohmann::json l = local_exponents(pts, nullptr, nullptr);
  ASSERT_EQ(l["along_I"].size(), 1u);
  EXPECT_NEAR(l["along_I"][0]["exponent"].get<double>(), 1.0, 1e-12);
  const double e_mean = 1.0 / std::sqrt(125.0);
  const double half = 1.96 * std::hypot(e_mean / 1.2, 0.1 / 12.0) / std::log(10.0);
  EXPECT_NEAR(l["along_I"][0]["ci95_high"].get<double>() - 1.0, half, 1e-12);
}
