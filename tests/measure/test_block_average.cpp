#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/core/random.hpp"
#include "grainflow/measure/block_average.hpp"
#include "grainflow/measure/steady_state.hpp"

using namespace grainflow;

namespace {
double gaussian(Random& r) {  // Box-Muller
  const double u1 = 1.0 - r.uniform(), u2 = r.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
}  // namespace

TEST(BlockAverage, RecoversTheAnalyticErrorOfAnAR1Series) {
  // x_t = a x_{t-1} + eps: var = 1/(1-a^2), SE of the mean -> sqrt(var (1+a)/(1-a) / n)
  const double a = 0.9;
  const std::size_t n = 1 << 18;
  double ratio_sum = 0.0;
  const int series = 8;
  for (int s = 0; s < series; ++s) {
    Random rng(100 + static_cast<std::uint64_t>(s));
    std::vector<double> x(n);
    double v = 0.0;
    for (auto& xi : x) xi = v = a * v + gaussian(rng);
    const double expected = std::sqrt(1.0 / (1 - a * a) * (1 + a) / (1 - a) / static_cast<double>(n));
    ratio_sum += block_average(x).stderr_ / expected;
  }
  EXPECT_NEAR(ratio_sum / series, 1.0, 0.1);
}

TEST(BlockAverage, UncorrelatedSeriesKeepsTheNaiveError) {
  Random rng(1);
  std::vector<double> x(1 << 14);
  for (auto& v : x) v = gaussian(rng);
  const BlockEstimate b = block_average(x);
  EXPECT_NEAR(b.stderr_ * std::sqrt(static_cast<double>(x.size())), 1.0, 0.1);
  EXPECT_NEAR(b.n_effective / static_cast<double>(x.size()), 1.0, 0.25);
}

TEST(SteadyState, MserFindsAKnownChangePoint) {
  // a decaying transient of 200 samples, then stationary noise
  Random rng(2);
  std::vector<double> x(1000);
  for (std::size_t k = 0; k < x.size(); ++k)
    x[k] = 0.1 * gaussian(rng) + (k < 200 ? 2.0 * (1.0 - static_cast<double>(k) / 200.0) : 0.0);
  const std::size_t cut = mser_truncation(x);
  EXPECT_GE(cut, 150u);
  EXPECT_LE(cut, 230u);
}
