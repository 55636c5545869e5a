// Steady homogeneous shear of ~1000 disks: a linear mean velocity profile of slope gammadot
// (no standing wave across the height) and a time-averaged sigma_yy equal to P.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "grainflow/run/shear_run.hpp"

using namespace grainflow;

namespace {
nlohmann::json sheared(double I, double strain) {
  ShearRunSpec s;
  s.inertial_number = I;
  s.softness = 1e-3;
  s.n = 1000;
  s.strain = strain;
  s.threads = 2;
  s.seed = 4;
  return run_shear(s);
}

void expect_steady_homogeneous_shear(const nlohmann::json& r) {
  const auto& prof = r["velocity_profile"];
  EXPECT_NEAR(prof["slope_over_gd"].get<double>(), 1.0, 0.05);
  EXPECT_LT(prof["max_deviation_over_gd_ly"].get<double>(), 0.03);
  EXPECT_NEAR(r["observables"]["sigma_yy_over_P"]["value"].get<double>(), 1.0, 0.02);
  const double mu = r["observables"]["mu_eff"]["value"].get<double>();
  EXPECT_GT(mu, 0.2);  // frictional grains, mu_p = 0.5: mu_eff(I) ~ 0.3 - 0.5 in this range
  EXPECT_LT(mu, 0.7);
}
}  // namespace

TEST(SteadyShear, LinearProfileAndPressureAtI0p1) { expect_steady_homogeneous_shear(sheared(0.1, 10.0)); }

TEST(SteadyShear, LinearProfileAndPressureAtI0p3) { expect_steady_homogeneous_shear(sheared(0.3, 20.0)); }

// Issue 20. Moving every grain up by the same height is a symmetry of the Lees-Edwards dynamics
// (with the wrap, a translation and a uniform boost): a copy of a sheared state moved up by
// Ly/2 must follow the same trajectory, v_y and omega grain by grain, to rounding, while the
// height control works. Before the fix the rescale of Ly changed the image velocity jump
// without the grains' velocities: the copies parted by 2.3e-4 in v_y within 10 steps (2.0e-6
// in one), and the cell boundary y = 0 became a special place, where a slip built up.
TEST(SteadyShear, MovingTheFlowUpByHalfTheCellChangesNothingButWhereItIs) {
  ShearRunSpec s;
  s.inertial_number = 0.5;
  s.n = 500;
  s.seed = 5;
  nlohmann::json prep;
  auto sim = prepare_shear(s, prep);
  sim->run_steps(static_cast<std::int64_t>(0.5 / (s.inertial_number * sim->dt())));
  Simulation twin(sim->params(), sim->particles(), sim->box());
  twin.restore_exact_state(sim->exact_state());
  Particles& q = twin.particles_mut();
  for (std::size_t i = 0; i < q.size(); ++i) {
    q.y[i] += 0.5 * twin.box().ly();
    twin.box().wrap(q.x[i], q.y[i], q.vx[i]);
  }
  twin.refresh();
  sim->refresh();
  const double ly0 = sim->box().ly();
  sim->run_steps(20);
  twin.run_steps(20);
  ASSERT_NE(sim->box().ly(), ly0);  // the height control moved the cell
  EXPECT_NEAR(sim->box().ly(), twin.box().ly(), 1e-10 * sim->box().ly());
  const Particles& a = sim->particles();
  std::vector<double> vy(a.size()), om(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) vy[a.id[i]] = a.vy[i], om[a.id[i]] = a.omega[i];
  double dvy = 0.0, dom = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    dvy = std::max(dvy, std::abs(q.vy[i] - vy[q.id[i]]));
    dom = std::max(dom, std::abs(q.omega[i] - om[q.id[i]]));
  }
  EXPECT_LT(dvy, 1e-10);
  EXPECT_LT(dom, 1e-10);
}

// Issue 20: at I = 0.5 the time-averaged profile had lost 11% of the imposed shear (slope 0.893
// at N = 2000, seed 5, 20 strain units, a residual of +-2.8 gammadot d and a dilute layer,
// phi 0.59 against 0.68, at y = 0); with the mean flow following the height it is linear.
TEST(SteadyShear, ProfileSlopeWithinTwoPercentAtI0p5) {
  ShearRunSpec s;
  s.inertial_number = 0.5;
  s.softness = 1e-3;
  s.n = 2000;
  s.strain = 20.0;
  s.seed = 5;
  s.threads = 2;
  s.profile_bins = 50;
  const nlohmann::json r = run_shear(s);
  EXPECT_NEAR(r["velocity_profile"]["slope_over_gd"].get<double>(), 1.0, 0.02);
  EXPECT_LT(r["velocity_profile"]["max_deviation_over_gd_ly"].get<double>(), 0.02);
}

// Issue 16: the height control's response capped in t_i. At I = 0.01 the default response
// (1 strain unit) is 100 t_i, over which sigma_yy wanders freely; capped at 10 t_i the control
// holds it closer to P sample by sample (measured at N = 1000: 0.036 against 0.004,
// docs/speed-vs-error.md). The record says which tau was used and keys the cap.
TEST(SteadyShear, ResponseCappedInInertialTimesHoldsSigmaYYCloser) {
  auto run = [](double cap) {
    ShearRunSpec s;
    s.inertial_number = 0.01;
    s.n = 300;
    s.strain = 1.5;
    s.steps_per_collision = 20.0;
    s.threads = 2;
    s.seed = 2;
    s.response_time_max = cap;
    return run_shear(s);
  };
  auto sd_after_half = [](const nlohmann::json& r) {
    const auto& v = r["series"]["sigma_yy_over_P"];
    const std::size_t first = v.size() / 3;
    double m = 0.0, m2 = 0.0;
    for (std::size_t k = first; k < v.size(); ++k) m += v[k].get<double>();
    m /= static_cast<double>(v.size() - first);
    for (std::size_t k = first; k < v.size(); ++k) m2 += (v[k].get<double>() - m) * (v[k].get<double>() - m);
    return std::sqrt(m2 / static_cast<double>(v.size() - first));
  };
  const nlohmann::json free_run = run(0.0), capped = run(10.0);
  EXPECT_DOUBLE_EQ(free_run["derived"]["pressure_response_time"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(capped["derived"]["pressure_response_time"].get<double>(), 10.0);
  ShearRunSpec key;
  EXPECT_FALSE(run_parameters(key).contains("pressure_response_max_time"));  // old records keep their keys
  key.response_time_max = 10.0;
  EXPECT_EQ(run_parameters(key)["pressure_response_max_time"], 10.0);
  EXPECT_LT(sd_after_half(capped), 0.4 * sd_after_half(free_run))
      << sd_after_half(capped) << " against " << sd_after_half(free_run);
  // at I = 0.2 the cap does not act: 1 / I = 5 t_i is already shorter
  ShearRunSpec fast;
  fast.inertial_number = 0.2;
  fast.response_time_max = 10.0;
  EXPECT_DOUBLE_EQ(response_time(fast), 5.0);
}

// The height control's identity (docs/model.md section 6): with w = P tau / (P tau + S dt) the
// mean over a window of w (sigma_yy/P - 1) is tau / T times the change of ln L_y across it,
// whatever the stiffness. Stiff grains at high I (S dt comparable to P tau) make w differ from 1,
// so a weight without S, or the plain excess, would not meet it.
TEST(SteadyShear, TheHeightControlPinsTheWeightedExcessOfSigmaYY) {
  ShearRunSpec s;
  s.inertial_number = 0.5;
  s.softness = 1e-4;
  s.n = 300;
  s.strain = 4.0;
  s.threads = 1;
  s.seed = 3;
  const nlohmann::json r = run_shear(s);
  const auto& e = r["observables"]["sigma_yy_over_P"];
  ASSERT_EQ(e["method"], "height-control identity with the S-weighting");
  const double w = e["mean_weight"].get<double>();
  EXPECT_LT(w, 0.95);  // the stiffness term matters here: 0.94
  EXPECT_GT(w, 0.0);
  const auto& ly = r["series"]["L_y"];
  const auto& strain = r["series"]["strain"];
  const std::size_t first = r["steady_state"]["start_sample"].get<std::size_t>(), last = ly.size() - 1;
  ASSERT_GE(first, 1u);
  // the first sample's steps follow sample first - 1; each sample's stress acts one step later
  const double tau_over_T = r["parameters"]["pressure_response_strain"].get<double>() /
                            (strain[last].get<double>() - strain[first - 1].get<double>());
  const double pinned = tau_over_T * (std::log(ly[last].get<double>()) - std::log(ly[first - 1].get<double>()));
  const double excess = e["weighted_excess"].get<double>(), plain = e["value"].get<double>() - 1.0;
  // the window's two end steps are counted differently on the two sides (a step's stress acts
  // at the next step), which leaves a residual at N = 300; the plain excess is off by 8 to 1400
  // times it (|excess - pinned| / |plain - pinned| 0.0007-0.13 over seeds 1-8, 2026-12-25)
  EXPECT_LT(std::abs(excess - pinned), 0.2 * std::abs(plain - pinned))
      << "weighted " << excess << " pinned " << pinned << " plain " << plain;
  // the errors: the pinned part and the weighting's free part, added in quadrature
  EXPECT_NEAR(e["stderr"].get<double>(),
              std::hypot(e["stderr_pinned"].get<double>(), e["stderr_weighting"].get<double>()), 1e-15);
  EXPECT_GT(e["stderr_weighting"].get<double>(), 0.0);
}
