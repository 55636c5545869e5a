#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "grainflow/core/random.hpp"
#include "grainflow/measure/autocorrelation.hpp"

using namespace grainflow;

namespace {
double gaussian(Random& r) {
  const double u1 = 1.0 - r.uniform(), u2 = r.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
}  // namespace

TEST(Autocorrelation, OrnsteinUhlenbeckCorrelationTimeIsRecovered) {
  // dv = -v/tau dt + noise, sampled exactly: v_{k+1} = a v_k + sqrt(1-a^2) xi, a = exp(-dt/tau)
  const double tau = 1.0, dt = tau / 40.0, a = std::exp(-dt / tau);
  const std::size_t grains = 200, samples = 16000;
  Random rng(21);
  std::vector<double> v(grains);
  for (auto& x : v) x = gaussian(rng);
  Autocorrelation ac(grains, 800, 16, 16);
  for (std::size_t s = 0; s < samples; ++s) {
    ac.add(v);
    for (auto& x : v) x = a * x + std::sqrt(1 - a * a) * gaussian(rng);
  }
  const std::vector<double> psi = ac.psi(0, ac.groups());
  ASSERT_EQ(psi.size(), 801u);
  EXPECT_NEAR(psi[40], std::exp(-1.0), 0.02);  // psi(tau) = 1/e
  const PersistenceTime pt = persistence_time(psi, dt, 5.0);
  EXPECT_TRUE(pt.converged);
  EXPECT_TRUE(pt.window_within_data);
  // the window [0, 5 Psi] keeps 1 - exp(-5) = 99.3% of an exponential's integral
  EXPECT_NEAR(pt.psi_time / tau, 1.0, 0.05);
}

TEST(PersistenceTime, SelfConsistentWindowIgnoresAWeakNoisyTail) {
  // exp(-t) plus a weak positive tail (0.02 out to t = 40) and noise, as psi looks at high I:
  // the first zero crossing lies far out and inflates the integral; the window does not
  const double dt = 0.025;
  Random rng(4);
  std::vector<double> psi;
  for (int k = 0; k <= 2400; ++k) {
    const double t = k * dt;
    psi.push_back(std::exp(-t) + (t < 40.0 ? 0.02 : 0.0) + 0.005 * gaussian(rng) * (t > 0));
  }
  psi[0] = 1.0;
  const PersistenceTime c5 = persistence_time(psi, dt, 5.0);
  EXPECT_TRUE(c5.converged);
  EXPECT_NEAR(c5.psi_time, 1.0 + 0.02 * 5.0 * c5.psi_time, 0.05);  // exp part + tail inside the window
  EXPECT_GT(c5.first_zero_time, 1.5);                              // the zero-crossing rule is far off
  // documented sensitivity: the result moves with c only through the tail inside the window
  const PersistenceTime c3 = persistence_time(psi, dt, 3.0), c8 = persistence_time(psi, dt, 8.0);
  EXPECT_LT(c3.psi_time, c5.psi_time);
  EXPECT_LT(c5.psi_time, c8.psi_time);
}

TEST(PersistenceTime, PureExponentialLosesOnlyTheCutTail) {
  std::vector<double> psi;
  const double dt = 0.01;
  for (int k = 0; k <= 3000; ++k) psi.push_back(std::exp(-k * dt));
  const PersistenceTime pt = persistence_time(psi, dt, 5.0);
  EXPECT_NEAR(pt.psi_time, 1.0 - std::exp(-5.0 * pt.psi_time), 1e-4);
}

// The reference for the bitwise tests: each origin t0 (every `every` samples) at each lag up to
// max_lag over the first `samples` of the series, the plain sum over each chunk's grains in
// order, the chunks in order, added in the order one sample at a time meets them (time, then
// origin); the sums at each lag, and their origins. `squared` pairs as the mean square
// displacement does.
Autocorrelation::LagSums sums_one_sample_at_a_time(const std::vector<std::vector<double>>& series, std::size_t samples,
                                                   std::size_t max_lag, std::size_t every, bool squared = false) {
  const std::size_t grains = series[0].size();
  std::vector<double> c(max_lag + 1, 0.0), count(max_lag + 1, 0.0);
  for (std::size_t t = 0; t < samples; ++t)
    for (std::size_t t0 = 0; t0 <= t; t0 += every) {
      const std::size_t lag = t - t0;
      if (lag > max_lag) continue;
      double s = 0.0;
      for (std::size_t lo = 0; lo < grains; lo += kGrainChunk) {
        double chunk = 0.0;
        const std::size_t hi = std::min(grains, lo + kGrainChunk);
        // each product added to the chunk's sum as it comes, as the engine's lanes do (this file,
        // like the engine's, compiles without FMA contraction: CMakeLists.txt)
        if (squared) {
          for (std::size_t i = lo; i < hi; ++i) chunk += (series[t][i] - series[t0][i]) * (series[t][i] - series[t0][i]);
        } else {
          for (std::size_t i = lo; i < hi; ++i) chunk += series[t0][i] * series[t][i];
        }
        s += chunk;
      }
      c[lag] += s;
      count[lag] += 1.0;
    }
  return {c, count};
}

// psi from those sums
std::vector<double> one_sample_at_a_time(const std::vector<std::vector<double>>& series, std::size_t samples,
                                         std::size_t max_lag, std::size_t every) {
  return Autocorrelation::psi_of(sums_one_sample_at_a_time(series, samples, max_lag, every));
}

std::vector<std::vector<double>> gaussian_series(std::size_t samples, std::size_t grains, std::uint64_t seed) {
  Random rng(seed);
  std::vector<std::vector<double>> series(samples, std::vector<double>(grains));
  for (auto& s : series)
    for (auto& x : s) x = gaussian(rng);
  return series;
}

// The dot products run several origins a pass and a block of samples at a time over a chunk of
// grains; each must be the plain sum over each chunk's grains in order, the chunks added in
// order, bit for bit, whatever the number of open origins (up to 7 here: one block of four and
// three left over), of samples waiting for their block (60 is 7 blocks of 8 and 4) and of threads.
TEST(Autocorrelation, SumsAreBitwiseThoseOfOneOriginAtATimeOnAnyNumberOfThreads) {
  const std::size_t grains = 1001, max_lag = 12, every = 2;  // two chunks of grains: 512 and 489
  const auto series = gaussian_series(60, grains, 5);
  const std::vector<double> ref = one_sample_at_a_time(series, series.size(), max_lag, every);
  for (int threads : {1, 2, 3}) {
    Autocorrelation ac(grains, max_lag, every, 1000);  // one group: its sums are the ones above
    for (const auto& s : series) ac.add(s, threads);
    const std::vector<double> psi = ac.psi(0, ac.groups());
    ASSERT_EQ(psi.size(), max_lag + 1);
    for (std::size_t l = 0; l <= max_lag; ++l) EXPECT_EQ(psi[l], ref[l]) << "lag " << l << ", " << threads << " threads";
  }
}

// A read or a checkpoint between blocks sees every sample added: after each count of samples
// (a block's first, middle and last) the sums over all groups (origins in groups of 2, so that
// the pending samples add to several) are those of one sample at a time, for psi's products and
// the mean square displacement's squared differences; a state saved with samples pending (paired
// into it) resumes to the same bits.
TEST(Autocorrelation, ReadsAndStatesBetweenBlocksHoldEverySampleAdded) {
  const std::size_t grains = 700, max_lag = 10, every = 3, group = 2;
  const auto series = gaussian_series(30, grains, 11);
  for (const bool squared : {false, true}) {
    const auto pairing = squared ? Autocorrelation::Pairing::SquaredDifference : Autocorrelation::Pairing::Product;
    Autocorrelation ac(grains, max_lag, every, group, pairing);
    for (std::size_t t = 1; t <= series.size(); ++t) {
      ac.add(series[t - 1], 2);
      const Autocorrelation::LagSums ref = sums_one_sample_at_a_time(series, t, max_lag, every, squared);
      const Autocorrelation::LagSums got = ac.lag_sums(0, ac.groups());
      EXPECT_EQ(got.count, ref.count) << t << " samples, squared " << squared;
      for (std::size_t l = 0; l <= max_lag; ++l)  // the groups' sums added in group order: to rounding
        EXPECT_NEAR(got.c[l], ref.c[l], 1e-12 * (std::abs(ref.c[l]) + std::abs(ref.c[0])) + 1e-12) << t << " samples, lag " << l;
    }
    ASSERT_GT(ac.groups(), 3u);
    Autocorrelation whole(grains, max_lag, every, group, pairing), resumed(grains, max_lag, every, group, pairing);
    for (std::size_t t = 0; t < 13; ++t) whole.add(series[t]);  // 13: a block and 5 pending
    resumed.restore(whole.state());
    for (std::size_t t = 13; t < series.size(); ++t) whole.add(series[t]), resumed.add(series[t]);
    for (std::size_t g = 0; g < whole.groups(); ++g) {
      EXPECT_EQ(resumed.lag_sums(g, g + 1).c, whole.lag_sums(g, g + 1).c) << "group " << g;
      EXPECT_EQ(resumed.lag_sums(g, g + 1).count, whole.lag_sums(g, g + 1).count) << "group " << g;
    }
  }
  // one group: the sums are the reference's bit for bit, psi's and the mean square displacement's
  for (const bool squared : {false, true}) {
    const auto pairing = squared ? Autocorrelation::Pairing::SquaredDifference : Autocorrelation::Pairing::Product;
    Autocorrelation ac(grains, max_lag, every, 1000, pairing);
    for (std::size_t t = 1; t <= series.size(); ++t) {
      ac.add(series[t - 1]);
      EXPECT_EQ(ac.lag_sums(0, 1).c, sums_one_sample_at_a_time(series, t, max_lag, every, squared).c)
          << t << " samples, squared " << squared;
    }
  }
}
