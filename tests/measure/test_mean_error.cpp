#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grainflow/core/random.hpp"
#include "grainflow/measure/exponential_tail.hpp"
#include "grainflow/measure/mean_error.hpp"
#include "grainflow/measure/steady_state.hpp"

using namespace grainflow;

namespace {
double gaussian(Random& r) {  // Box-Muller
  const double u1 = 1.0 - r.uniform(), u2 = r.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// unit-variance AR(1) with correlation time tau [samples], started in its stationary state
std::vector<double> ar1(Random& rng, std::size_t n, double tau) {
  const double a = std::exp(-1.0 / tau), s = std::sqrt(1.0 - a * a);
  std::vector<double> x(n);
  double v = gaussian(rng);
  for (auto& xi : x) xi = v = a * v + s * gaussian(rng);
  return x;
}

// the exact variance of the mean of n samples of that AR(1)
double ar1_variance_of_mean(std::size_t n, double tau) {
  const double a = std::exp(-1.0 / tau);
  double sum = 1.0;
  for (std::size_t k = 1; k < n; ++k)
    sum += 2.0 * (1.0 - static_cast<double>(k) / static_cast<double>(n)) * std::pow(a, k);
  return sum / static_cast<double>(n);
}

// over many realisations: <reported stderr^2> / true variance of the mean, and the fraction flagged
struct Calibration {
  double variance_ratio = 0.0, flagged = 0.0;
};
template <class Make>
Calibration calibrate(Make make, double true_variance, int realisations, std::uint64_t seed) {
  Random rng(seed);
  Calibration c;
  for (int r = 0; r < realisations; ++r) {
    const MeanError e = mean_error(make(rng));
    c.variance_ratio += e.stderr_ * e.stderr_ / true_variance;
    c.flagged += e.reliable ? 0.0 : 1.0;
  }
  c.variance_ratio /= realisations;
  c.flagged /= realisations;
  return c;
}
}  // namespace

TEST(MeanError, UncorrelatedSeriesKeepsTheNaiveError) {
  Random rng(1);
  std::vector<double> x(1 << 14);
  for (auto& v : x) v = gaussian(rng);
  const MeanError e = mean_error(x);
  EXPECT_NEAR(e.stderr_ * std::sqrt(static_cast<double>(x.size())), 1.0, 0.05);
  EXPECT_NEAR(e.n_effective / static_cast<double>(x.size()), 1.0, 0.15);
  EXPECT_TRUE(e.reliable);
}

TEST(MeanError, RecoversTheExactErrorOfARunLengthAR1Series) {
  // 300 samples (a run's), correlation time 5 samples: blocking with >= 8 blocks gave 0.70x the
  // variance here (docs/error-bars.md); the monotone sequence errs on the safe side, by about 13%
  // in variance (6% in the error) at this length
  const Calibration c = calibrate([](Random& r) { return ar1(r, 300, 5.0); }, ar1_variance_of_mean(300, 5.0), 400, 7);
  EXPECT_GT(c.variance_ratio, 0.95);
  EXPECT_LT(c.variance_ratio, 1.2);
  EXPECT_LT(c.flagged, 0.2);
}

TEST(MeanError, ACorrelationTimeOfATwentiethOfTheSeriesIsRightOrFlagged) {
  // tau = n/20: 5 independent samples' worth; blocking reported 0.45x the variance
  const std::size_t n = 300;
  const Calibration c =
      calibrate([&](Random& r) { return ar1(r, n, n / 20.0); }, ar1_variance_of_mean(n, n / 20.0), 400, 8);
  EXPECT_GT(c.variance_ratio, 0.85);
  EXPECT_LT(c.variance_ratio, 1.25);
  EXPECT_GT(c.flagged, 0.8);  // n_eff ~ 5 < 20: the record says the error is approximate
}

TEST(MeanError, ASlowModeBesideAFastOneIsCounted) {
  // a fast mode (tau 2) plus a slow one (tau = n/40) carrying a third of the variance
  const std::size_t n = 2000;
  const double amp = 0.7;
  const double truth = ar1_variance_of_mean(n, 2.0) + amp * amp * ar1_variance_of_mean(n, n / 40.0);
  const Calibration c = calibrate(
      [&](Random& r) {
        std::vector<double> x = ar1(r, n, 2.0);
        const std::vector<double> slow = ar1(r, n, n / 40.0);
        for (std::size_t k = 0; k < n; ++k) x[k] += amp * slow[k];
        return x;
      },
      truth, 200, 9);
  EXPECT_GT(c.variance_ratio, 0.85);
  EXPECT_LT(c.variance_ratio, 1.3);
}

TEST(MeanError, ASlowDriftWidensTheErrorInsteadOfShrinkingIt) {
  // noise plus a sinusoid of 1.4 series lengths at a random phase: the true error of the mean is
  // the scatter over phases; the estimate must not fall below it
  const std::size_t n = 300;
  Random phases(10);
  std::vector<double> means;
  double reported = 0.0;
  const int realisations = 400;
  for (int r = 0; r < realisations; ++r) {
    const double phase = 2.0 * std::numbers::pi * phases.uniform();
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k)
      x[k] = gaussian(phases) + 0.5 * std::sin(2.0 * std::numbers::pi * 0.7 * static_cast<double>(k) / n + phase);
    const MeanError e = mean_error(x);
    means.push_back(e.mean);
    reported += e.stderr_ * e.stderr_;
  }
  double var = 0.0;
  for (double m : means) var += m * m;  // the ensemble mean is 0
  var /= realisations;
  EXPECT_GT(reported / realisations / var, 1.0);
}

TEST(MeanError, AConstantSeriesHasNoError) {
  const MeanError e = mean_error(std::vector<double>(100, 3.5));
  EXPECT_DOUBLE_EQ(e.mean, 3.5);
  EXPECT_EQ(e.stderr_, 0.0);
}

// Groups whose data overlap, as the mean square displacement's do (a group of origins spans a
// strain unit, its lags five): each group's value is the mean of a window of W independent
// increments starting at the group, and the estimate is the groups' mean. Over many
// realisations the plain delete-one-group jackknife reports about 1/sqrt(W) of the error; the
// correlated jackknife reports it; for independent groups (W = 1) both do.
TEST(CorrelatedJackknife, GroupsWithOverlappingWindowsGetTheirTrueError) {
  for (const std::size_t w : {std::size_t{1}, std::size_t{5}}) {
    Random rng(11 + w);
    const std::size_t groups = 60;
    const int realisations = 400;
    std::vector<double> estimates;
    double reported = 0.0, plain = 0.0;
    for (int r = 0; r < realisations; ++r) {
      std::vector<double> z(groups + w), y(groups);
      for (double& v : z) v = gaussian(rng);
      double sum = 0.0;
      for (std::size_t g = 0; g < groups; ++g) {
        for (std::size_t k = 0; k < w; ++k) y[g] += z[g + k] / static_cast<double>(w);
        sum += y[g];
      }
      std::vector<double> loo;
      for (double v : y) loo.push_back((sum - v) / static_cast<double>(groups - 1));
      const double theta = sum / static_cast<double>(groups);
      estimates.push_back(theta);
      const MeanError e = correlated_jackknife(theta, loo);
      EXPECT_NEAR(e.mean, theta, 1e-12);  // the mean's jackknife is the mean itself
      reported += e.stderr_ * e.stderr_ / realisations;
      plain += jackknife_stderr(loo) * jackknife_stderr(loo) / realisations;
    }
    double m = 0.0, var = 0.0;
    for (double t : estimates) m += t / realisations;
    for (double t : estimates) var += (t - m) * (t - m) / (realisations - 1);
    // as errors (rms reported over the realisations' scatter): inside the project's bar [0.75,
    // 1.33] with room; the monotone sequence errs on the safe side on 60 samples (1.19 here)
    const double ratio = std::sqrt(reported / var), plain_ratio = std::sqrt(plain / var);
    EXPECT_GT(ratio, 0.85) << "W = " << w;
    EXPECT_LT(ratio, 1.25) << "W = " << w;
    if (w == 1) {
      EXPECT_NEAR(plain_ratio, 1.0, 0.1);
    } else {
      EXPECT_LT(plain_ratio, 0.65) << "the plain jackknife, W = " << w;
    }
  }
}

TEST(SteadyState, HalvesOfAStationaryAR1SeriesRarelyExceedTheDriftThreshold) {
  // the drift test's false-alarm rate on one series: below 0.5% at kDriftZ
  Random rng(11);
  int alarms = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t)
    if (compare_halves(ar1(rng, 300, 3.0), 0).z >= kDriftZ) ++alarms;
  EXPECT_LT(static_cast<double>(alarms) / trials, 0.005);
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
