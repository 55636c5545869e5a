// psi's ringing, measured over the origin groups: the period and share of a known oscillation
// in grain velocities, with jackknife errors that hold them, and no significant peak without one.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grainflow/core/random.hpp"
#include "grainflow/measure/spectral_peak.hpp"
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
    for (std::size_t i = 0; i < grains; ++i)
      v[i] = std::sqrt(1.0 - a) * ou[i] + std::sqrt(2.0 * a) * std::cos(omega * t + phase[i]);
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
    const nlohmann::json r =
        psi_ringing(ringing_grains(0.4, 5.0, 10.9, 40.0, dt, 100 + static_cast<std::uint64_t>(s)), 0, dt);
    ASSERT_TRUE(r["period_stderr"].is_number()) << s << ": " << r.dump();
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
  // (measured: weight 0.0047 against a scatter of 0.0052, period 0.0128 against 0.0087)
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
  EXPECT_TRUE(late["window_short"].get<bool>());  // the fit's 10 periods, 109 t_i, hold 2.7 of its 40 t_i
}

TEST(PsiRinging, AWeakRingIsSignificantAndANoisePeakIsNot) {
  const double dt = 0.2;
  // a ring of 0.05 in 200 grains: its weight stands well above its error
  const nlohmann::json weak = psi_ringing(ringing_grains(0.05, 5.0, 10.9, 40.0, dt, 11), 0, dt);
  ASSERT_TRUE(weak["found"].get<bool>());
  EXPECT_TRUE(weak["significant"].get<bool>()) << weak.dump();
  EXPECT_NEAR(weak["period"].get<double>(), 10.9, 0.05 * 10.9);
  // no ring, 1 or 2 grains: psi's noise makes rings of 0.01 and more (in 6 of the 12 cases), each
  // within 3 of its errors where every replicate holds it (3 of them), null where one does not
  int noise_peaks = 0;
  for (std::size_t grains : {1, 2})
    for (std::uint64_t seed = 20; seed < 26; ++seed) {
      const nlohmann::json r = psi_ringing(ringing_grains(0.0, 5.0, 10.9, 40.0, dt, seed, grains), 0, dt);
      if (!r.value("found", false)) continue;
      EXPECT_NE(r["significant"], true) << r.dump();
      for (const auto& ring : r["peaks"]) {  // what the rules keep of the noise's candidates
        EXPECT_GE(ring["weight"].get<double>(), kRingingPeakWeight);
        EXPECT_GE(std::numbers::pi * ring["lifetime"].get<double>() / ring["period"].get<double>(), kMinRingQuality);
      }
      noise_peaks += r["weight_stderr"].is_number();
    }
  EXPECT_GT(noise_peaks, 0);  // the rule was put to the test
}

TEST(PsiRinging, ARingOnASlowDecayIsFoundWithinItsErrors) {
  // psi's make-up at (0.001, 1e-3) with 4x10^4 grains: a slow decay (68 t_i), a ring of 0.14
  // lasting 22 t_i at 10.4 t_i, a window of 800 lags of 0.2777 t_i
  const double dt = 0.2777, a = 0.14;
  const nlohmann::json r = psi_ringing(ringing_grains(a, 68.0, 10.4, 22.0, dt, 31), 0, dt);
  ASSERT_TRUE(r["found"].get<bool>());
  ASSERT_TRUE(r["weight_stderr"].is_number());
  const double weight = r["weight"].get<double>(), se = r["weight_stderr"].get<double>();
  EXPECT_NEAR(weight, a, 3.0 * se + 0.1 * a) << weight << " +- " << se;
  EXPECT_TRUE(r["significant"].get<bool>());
  EXPECT_NEAR(r["period"].get<double>(), 10.4, 0.03 * 10.4);
  EXPECT_NEAR(r["lifetime"].get<double>(), 22.0, 3.0 * r["lifetime_stderr"].get<double>() + 0.15 * 22.0);
  EXPECT_FALSE(r["window_short"].get<bool>());  // 104 t_i hold 4.7 lifetimes
}

TEST(PsiRinging, TwoRingsSideBySideAreReadAsOne) {
  // two rings of 0.07 at 10.4 and 9.7 t_i on psi's decays at (0.001, 1e-3): S has two maxima with a
  // dip between. The band to the nearest minimum, as records of 2026-12-24 read it, closed at the
  // dip; the prominence does not
  const double dt = 0.2777;
  std::vector<double> psi(801);
  for (std::size_t k = 0; k < psi.size(); ++k) {
    const double t = static_cast<double>(k) * dt, w1 = 2.0 * std::numbers::pi / 10.4, w2 = 2.0 * std::numbers::pi / 9.7;
    psi[k] = 0.35 * std::exp(-t / 3.4) + 0.44 * std::exp(-t / 68.0) +
             0.07 * std::exp(-t / 40.0) * (std::cos(w1 * t) + std::cos(w2 * t));
  }
  const double longest = dt * static_cast<double>(psi.size() - 1);
  EXPECT_NEAR(strongest_oscillation(psi, dt, 4.0 * dt, 0.5 * longest).weight, 0.14, 0.1 * 0.14);  // measured 0.136
  const RingFit f = psi_rings(psi, dt);
  ASSERT_TRUE(f.converged);
  ASSERT_EQ(f.rings.size(), 1u);  // the second maximum is within two resolutions: one candidate
  // one ring for the pair reads their sum to within the beat's shortening of its envelope
  // (measured 0.164: +17%)
  EXPECT_GT(f.rings.front().weight, 0.14);
  EXPECT_LT(f.rings.front().weight, 1.3 * 0.14);
  EXPECT_NEAR(f.rings.front().period, 10.05, 0.4);  // between the two
}

TEST(PsiRinging, RingsTooWeakOrTooDampedAreDropped) {
  const double dt = 0.2;
  auto curve = [&](double weak, double damped_tau) {
    std::vector<double> psi(801);
    for (std::size_t k = 0; k < psi.size(); ++k) {
      const double t = static_cast<double>(k) * dt;
      psi[k] = 0.5 * std::exp(-t / 5.0) + 0.3 * std::exp(-t / 40.0) * std::cos(2.0 * std::numbers::pi * t / 10.9) +
               weak * std::exp(-t / 30.0) * std::cos(2.0 * std::numbers::pi * t / 4.3) +
               0.2 * std::exp(-t / damped_tau) * std::cos(2.0 * std::numbers::pi * t / 25.0);
    }
    return psi;
  };
  // a ring of 0.008 at 4.3 t_i: a candidate (its area is above 0.005), then below kRingingPeakWeight
  RingFit f = psi_rings(curve(0.008, 25.0), dt);
  ASSERT_TRUE(f.converged);
  for (const Ring& r : f.rings) EXPECT_GE(r.weight, kRingingPeakWeight) << r.period;
  EXPECT_NEAR(f.rings.front().weight, 0.3, 1e-3);
  EXPECT_NEAR(f.rings.front().period, 10.9, 1e-2);
  // the same ring of 0.015: kept
  f = psi_rings(curve(0.015, 25.0), dt);
  ASSERT_EQ(f.rings.size(), 3u);
  // an oscillation at 25 t_i that dies in 5 t_i (Q = 0.63) makes no maximum of S: no candidate,
  // no ring (from Q = 1.1, tau = 9 t_i, S has one and the fit keeps it)
  f = psi_rings(curve(0.0, 5.0), dt);
  ASSERT_EQ(f.rings.size(), 1u);
  EXPECT_NEAR(f.rings.front().period, 10.9, 0.05);
}
