#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "grainflow/core/input_error.hpp"
#include "grainflow/sim/preparation.hpp"

using namespace grainflow;

namespace {
std::vector<double> diameters_of(const RandomGas& gas) {
  std::vector<double> d;
  for (std::size_t i = 0; i < gas.grains.size(); ++i) d.push_back(2.0 * gas.grains.radius[i]);
  return d;
}
double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
}  // namespace

TEST(Preparation, QuantileSizesAreTheMidpointQuantilesInARandomOrder) {
  PackingSpec spec;
  spec.n = 500;
  spec.seed = 3;
  const std::vector<double> d = diameters_of(random_gas(spec, 1.0));
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < spec.n; ++k)
    EXPECT_NEAR(sorted[k], 0.8 + 0.4 * (static_cast<double>(k) + 0.5) / 500.0, 1e-12);
  EXPECT_NE(d, sorted);  // placed in a random order, not by size
  EXPECT_NEAR(mean(d), 1.0, 1e-12);
}

TEST(Preparation, QuantileSizesAreTheSameSetForEverySeed) {
  PackingSpec a, b;
  a.n = b.n = 300;
  a.seed = 1;
  b.seed = 2;
  std::vector<double> da = diameters_of(random_gas(a, 1.0)), db = diameters_of(random_gas(b, 1.0));
  EXPECT_NE(da, db);
  std::sort(da.begin(), da.end());
  std::sort(db.begin(), db.end());
  EXPECT_EQ(da, db);
}

TEST(Preparation, IndependentSizesScatterBetweenSeedsAsTheirSampleMeanShould) {
  // i.i.d. uniform on [0.8, 1.2]: the sample mean of N = 1000 scatters by 0.4 / sqrt(12 N)
  PackingSpec spec;
  spec.n = 1000;
  spec.sizes = SizeSampling::Independent;
  std::vector<double> means;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    spec.seed = seed;
    means.push_back(mean(diameters_of(random_gas(spec, 1.0))));
  }
  const double m = mean(means);
  double var = 0.0;
  for (double x : means) var += (x - m) * (x - m);
  const double sd = std::sqrt(var / 39.0), expected = 0.4 / std::sqrt(12.0 * 1000.0);
  EXPECT_GT(sd, 0.7 * expected);
  EXPECT_LT(sd, 1.3 * expected);
}

TEST(Preparation, AnUnknownSizeSamplingIsRefusedByName) {
  EXPECT_EQ(size_sampling_from_string("quantiles", "--size-sampling"), SizeSampling::Quantiles);
  EXPECT_EQ(size_sampling_from_string("independent", "--size-sampling"), SizeSampling::Independent);
  try {
    size_sampling_from_string("iid", "--size-sampling");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--size-sampling"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("quantiles"), std::string::npos);
  }
}
