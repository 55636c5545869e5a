// psi's ringing, measured over the origin groups: the period and share of a known oscillation
// in grain velocities, with jackknife errors that hold them, and no significant peak without one.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grainflow/core/random.hpp"
#include "grainflow/run/psi_ringing.hpp"

using namespace grainflow;

namespace {
double gaussian(Random& r) {
  const double u1 = 1.0 - r.uniform(), u2 = r.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// each grain's v = sqrt(1 - a) OU(tau) + sqrt(2 a) cos(omega t + phi_i(t)), phi_i diffusing at
// rate 1/tau_r: psi = (1 - a) e^{-t/tau} + a e^{-t/tau_r} cos(omega t)
Autocorrelation ringing_grains(double a, double tau, double period, double tau_r, double dt, std::uint64_t seed,
                               std::size_t grains = 200) {
  const std::size_t samples = 8000;
  Random rng(seed);
  std::vector<double> ou(grains), phase(grains), v(grains);
  for (auto& x : ou) x = gaussian(rng);
  for (auto& x : phase) x = 2.0 * std::numbers::pi * rng.uniform();
  const double decay = std::exp(-dt / tau), omega = 2.0 * std::numbers::pi / period;
  Autocorrelation ac(grains, 800, 16, 16);
  for (std::size_t s = 0; s < samples; ++s) {
    const double t = static_cast<double>(s) * dt;
    for (std::size_t i = 0; i < grains; ++i) v[i] = std::sqrt(1.0 - a) * ou[i] + std::sqrt(2.0 * a) * std::cos(omega * t + phase[i]);
    ac.add(v);
    for (std::size_t i = 0; i < grains; ++i) {
      ou[i] = decay * ou[i] + std::sqrt(1.0 - decay * decay) * gaussian(rng);
      phase[i] += std::sqrt(2.0 * dt / tau_r) * gaussian(rng);  // <cos> decays as e^{-t/tau_r}
    }
  }
  return ac;
}
}  // namespace

TEST(PsiRinging, AKnownOscillationsPeriodAndShareAreFoundWithinTheirErrors) {
  const double dt = 0.2;
  const Autocorrelation ac = ringing_grains(0.4, 5.0, 10.9, 40.0, dt, 5);
  const nlohmann::json r = psi_ringing(ac, 0, dt);
  ASSERT_TRUE(r["found"].get<bool>());
  EXPECT_TRUE(r["significant"].get<bool>());
  ASSERT_TRUE(r["period_stderr"].is_number());
  ASSERT_TRUE(r["weight_stderr"].is_number());
  const double period = r["period"].get<double>(), se_p = r["period_stderr"].get<double>();
  const double weight = r["weight"].get<double>(), se_w = r["weight_stderr"].get<double>();
  EXPECT_NEAR(period, 10.9, std::max(3.0 * se_p, 0.02 * 10.9)) << period << " +- " << se_p;
  EXPECT_NEAR(weight, 0.4, 3.0 * se_w + 0.1 * 0.4) << weight << " +- " << se_w;
  EXPECT_GT(se_w, 0.0);
  EXPECT_LT(se_w, 0.02);  // 200 grains and 29 groups pin it (0.004 measured)
}

TEST(PsiRinging, NoOscillationGivesNoSignificantPeak) {
  const double dt = 0.2;
  const nlohmann::json r = psi_ringing(ringing_grains(0.0, 5.0, 10.9, 40.0, dt, 7), 0, dt);
  EXPECT_FALSE(r.value("found", false) && r.value("significant", false)) << r.dump();
}

TEST(PsiRinging, ItsErrorsMatchTheScatterBetweenSeeds) {
  // the jackknife's errors against 10 independent seeds' scatter of period and weight
  const double dt = 0.2;
  std::vector<double> periods, weights;
  double se_p = 0.0, se_w = 0.0;
  const int seeds = 10;
  for (int s = 0; s < seeds; ++s) {
    const nlohmann::json r = psi_ringing(ringing_grains(0.4, 5.0, 10.9, 40.0, dt, 100 + static_cast<std::uint64_t>(s)), 0, dt);
    ASSERT_TRUE(r["period_stderr"].is_number());
    periods.push_back(r["period"].get<double>());
    weights.push_back(r["weight"].get<double>());
    se_p += r["period_stderr"].get<double>() / seeds;
    se_w += r["weight_stderr"].get<double>() / seeds;
  }
  auto scatter = [](const std::vector<double>& x) {
    double m = 0.0, ss = 0.0;
    for (double v : x) m += v / static_cast<double>(x.size());
    for (double v : x) ss += (v - m) * (v - m);
    return std::sqrt(ss / static_cast<double>(x.size() - 1));
  };
  // 10 seeds pin a standard deviation to about +-25%: a factor 2 either way is a wrong error
  // (measured: weight 0.0042 against a scatter of 0.0037, period 0.0112 against 0.0079)
  EXPECT_GT(se_w / scatter(weights), 0.5) << se_w << " against " << scatter(weights);
  EXPECT_LT(se_w / scatter(weights), 2.0) << se_w << " against " << scatter(weights);
  EXPECT_GT(se_p / scatter(periods), 0.5) << se_p << " against " << scatter(periods);
  EXPECT_LT(se_p / scatter(periods), 2.0) << se_p << " against " << scatter(periods);
}

TEST(PsiRinging, TheSteadyWindowsGroupsAloneGiveTheSameRing) {
  // the groups from the 6th on, as a run whose steady window starts late reads them
  const double dt = 0.2;
  const Autocorrelation ac = ringing_grains(0.4, 5.0, 10.9, 40.0, dt, 5);
  const nlohmann::json late = psi_ringing(ac, 6, dt), all = psi_ringing(ac, 0, dt);
  ASSERT_TRUE(late["found"].get<bool>());
  ASSERT_TRUE(late["weight_stderr"].is_number());
  EXPECT_GT(late["weight_stderr"].get<double>(), all["weight_stderr"].get<double>());  // fewer groups
  EXPECT_NEAR(late["period"].get<double>(), 10.9, 3.0 * late["period_stderr"].get<double>() + 0.02 * 10.9);
  EXPECT_NEAR(late["weight"].get<double>(), 0.4, 3.0 * late["weight_stderr"].get<double>() + 0.04);
  EXPECT_FALSE(late["band_clipped"].get<bool>());
}

TEST(PsiRinging, AWeakRingIsSignificantAndANoisePeakIsNot) {
  const double dt = 0.2;
  // a ring of 0.05 in 200 grains: its weight stands well above its error
  const nlohmann::json weak = psi_ringing(ringing_grains(0.05, 5.0, 10.9, 40.0, dt, 11), 0, dt);
  ASSERT_TRUE(weak["found"].get<bool>());
  EXPECT_TRUE(weak["significant"].get<bool>()) << weak.dump();
  EXPECT_NEAR(weak["period"].get<double>(), 10.9, 0.05 * 10.9);
  // no ring, 3 grains: psi's noise makes peaks of 0.01 and more, each within 3 of its errors
  int noise_peaks = 0;
  for (std::uint64_t seed = 20; seed < 26; ++seed) {
    const nlohmann::json r = psi_ringing(ringing_grains(0.0, 5.0, 10.9, 40.0, dt, seed, 3), 0, dt);
    if (!r.value("found", false)) continue;
    ++noise_peaks;
    ASSERT_TRUE(r["weight_stderr"].is_number()) << r.dump();
    EXPECT_FALSE(r["significant"].get<bool>()) << r.dump();
  }
  EXPECT_GT(noise_peaks, 0);  // the rule was put to the test
}
