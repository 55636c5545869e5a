#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "grainflow/core/random.hpp"
#include "grainflow/measure/exponential_tail.hpp"
#include "grainflow/measure/histogram.hpp"

using namespace grainflow;

namespace {

// mean and standard deviation of a list
struct Moments {
  double mean, sd;
};
Moments moments(const std::vector<double>& v) {
  double m = 0.0, ss = 0.0;
  for (double x : v) m += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - m) * (x - m);
  return {m, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

// One synthetic run: `groups` groups of `per_group` |f|-like values from a Weibull law of shape
// 1.3 (a tail that is curved in ln p, as the measured |f_y| tails are), with each group's own
// scale (its RMS) standing in for a run's delta f.
struct SyntheticRun {
  std::vector<FineHistogram> groups;
  std::vector<double> group_rms;
};
SyntheticRun synthetic_run(Random& rng, std::size_t groups, std::size_t per_group) {
  SyntheticRun r;
  for (std::size_t g = 0; g < groups; ++g) {
    FineHistogram h(0.005);
    double ss = 0.0;
    for (std::size_t k = 0; k < per_group; ++k) {
      const double x = std::pow(-std::log(1.0 - rng.uniform()), 1.0 / 1.3);
      h.add(x);
      ss += x * x;
    }
    r.groups.push_back(h);
    r.group_rms.push_back(std::sqrt(ss / static_cast<double>(per_group)));
  }
  return r;
}

// the scale of all groups and of every union but one: the mean of the groups' RMS
void scales(const SyntheticRun& r, double& all, std::vector<double>& without) {
  const auto g = static_cast<double>(r.group_rms.size());
  double sum = 0.0;
  for (double s : r.group_rms) sum += s;
  all = sum / g;
  without.clear();
  for (double s : r.group_rms) without.push_back((sum - s) / (g - 1.0));
}

}  // namespace

TEST(Jackknife, OfTheMeanIsTheStandardErrorOfTheMean) {
  // the leave-one-out means of x_1..x_n give exactly sd / sqrt(n) (Efron & Stein 1981)
  const std::vector<double> x{1.0, 4.0, 2.5, -3.0, 7.0, 0.5};
  const auto n = static_cast<double>(x.size());
  double sum = 0.0;
  for (double v : x) sum += v;
  std::vector<double> loo;
  for (double v : x) loo.push_back((sum - v) / (n - 1.0));
  EXPECT_NEAR(jackknife_stderr(loo), moments(x).sd / std::sqrt(n), 1e-12);
  EXPECT_TRUE(std::isnan(jackknife_stderr({1.0})));
}

TEST(ExponentialTailJackknife, TheFitOfAllGroupsIsTheFitOfTheirUnion) {
  Random rng(5);
  const SyntheticRun r = synthetic_run(rng, 8, 5000);
  double all = 0.0;
  std::vector<double> without;
  scales(r, all, without);
  FineHistogram u = r.groups[0];
  for (std::size_t g = 1; g < r.groups.size(); ++g) u.merge(r.groups[g]);
  const TailEstimate e = exponential_tail_jackknife(r.groups, all, without, 1.0);
  const TailFit direct = exponential_tail(u.linear_pdf(200), all, 1.0);
  ASSERT_TRUE(e.fit.ok);
  EXPECT_EQ(e.fit.beta, direct.beta);
  EXPECT_EQ(e.replicas, 8u);
  EXPECT_THROW(exponential_tail_jackknife(r.groups, all, {1.0}, 1.0), std::invalid_argument);
}

// The error must match the scatter of beta over independent runs, where the scatter of the fits
// to single groups (the estimator before it) overstates it: each group's fit stops at a lower x.
TEST(ExponentialTailJackknife, ItsErrorMatchesTheScatterOverIndependentRuns) {
  Random rng(11);
  constexpr int kRuns = 300;
  std::vector<double> beta, se2, group_se2;
  for (int run = 0; run < kRuns; ++run) {
    const SyntheticRun r = synthetic_run(rng, 8, 4000);
    double all = 0.0;
    std::vector<double> without;
    scales(r, all, without);
    const TailEstimate e = exponential_tail_jackknife(r.groups, all, without, 1.0);
    ASSERT_TRUE(e.fit.ok);
    ASSERT_TRUE(std::isfinite(e.stderr_));
    beta.push_back(e.fit.beta);
    se2.push_back(e.stderr_ * e.stderr_);
    std::vector<double> single;
    for (const auto& h : r.groups) single.push_back(exponential_tail(h.linear_pdf(200), all, 1.0).beta);
    group_se2.push_back(moments(single).sd * moments(single).sd / static_cast<double>(single.size()));
  }
  const double scatter = moments(beta).sd;
  const double jack = std::sqrt(moments(se2).mean), groups = std::sqrt(moments(group_se2).mean);
  // 300 runs know the scatter to about 4%
  EXPECT_GT(scatter / jack, 0.85) << "scatter " << scatter << " jackknife " << jack;
  EXPECT_LT(scatter / jack, 1.18) << "scatter " << scatter << " jackknife " << jack;
  EXPECT_LT(scatter / groups, 0.85) << "scatter " << scatter << " single groups " << groups;
}
