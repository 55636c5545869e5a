#include "grainflow/run/transverse_diffusion.hpp"

#include <algorithm>
#include <cmath>

#include "grainflow/measure/exponential_tail.hpp"
#include "grainflow/measure/mean_error.hpp"
#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/sim/measurement_threads.hpp"

namespace grainflow {

namespace {

double strain_per_sample(const Simulation& sim, const MeasurementPlan& plan) {
  return static_cast<double>(plan.steps_per_sample) * sim.box().shear_rate() * sim.dt();
}

std::size_t lag_samples(double strain, double per_sample) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(strain / per_sample)));
}

}  // namespace

double fitted_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double den = n * sxx - sx * sx;
  return x.size() >= 2 && den > 0.0 ? (n * sxy - sx * sy) / den : NAN;
}

TransverseDiffusion::TransverseDiffusion(const Simulation& sim, const MeasurementPlan& plan)
    : steps_per_sample_(plan.steps_per_sample),
      strain_per_sample_(strain_per_sample(sim, plan)),
      origin_every_(lag_samples(0.25, strain_per_sample_)),
      height_(sim.particles().size()),
      msd_(sim.particles().size(), lag_samples(kMaxLagStrain, strain_per_sample_), origin_every_, 4,
           Autocorrelation::Pairing::SquaredDifference) {}

void TransverseDiffusion::start_late(std::int64_t steps_seen) {
  LateStartingPart::start_late(steps_seen);
  steps_seen_ = steps_seen / steps_per_sample_ * steps_per_sample_;  // sample() adds one cadence
}

void TransverseDiffusion::sample(const Simulation& sim) {
  steps_seen_ += steps_per_sample_;
  if (msd_.samples() == 0) first_sample_step_ = steps_seen_;
  const Particles& p = sim.particles();
  height_.add(p.id.data(), p.y.data(), p.size(), sim.box().ly(), measurement_threads(sim));
  msd_.add(height_.displacement(), measurement_threads(sim));
}

void TransverseDiffusion::report(const SteadyWindow& window, nlohmann::json& record) const {
  nlohmann::json& o = record["observables"];
  // the origin groups that start in the steady window (origin sample s was taken at step
  // first_sample_step_ + s steps_per_sample)
  std::size_t g0 = 0;
  while (g0 < msd_.groups() &&
         first_sample_step_ + static_cast<std::int64_t>(msd_.group_start(g0)) * steps_per_sample_ < window.first_step)
    ++g0;
  const std::size_t fit_from = lag_samples(kFitFromStrain, strain_per_sample_);
  const Autocorrelation::LagSums all = msd_.lag_sums(g0, msd_.groups());
  // D / (d^2 gammadot) = slope / 2, the MSD's [d^2] least-squares slope over lags [1, 5] strain
  // units, from sums of the groups (all, or all but one for the jackknife)
  const auto read = [&](const Autocorrelation::LagSums& s, std::vector<double>* lags, std::vector<double>* means) {
    std::vector<double> lag, msd;
    for (std::size_t l = 0; l < s.c.size() && s.count[l] > 0.0; ++l) {
      const double m = s.c[l] / (s.count[l] * static_cast<double>(msd_.grains()));
      if (lags) lags->push_back(static_cast<double>(l) * strain_per_sample_), means->push_back(m);
      if (l >= fit_from) lag.push_back(static_cast<double>(l) * strain_per_sample_), msd.push_back(m);
    }
    // the whole fit range, or no value: a window that reaches only part of it says nothing of D
    return lag.size() + fit_from == s.c.size() ? 0.5 * fitted_slope(lag, msd) : NAN;
  };
  std::vector<double> lags, msd;
  const double D = read(all, &lags, &msd);
  std::vector<double> loo;
  for (std::size_t g = g0; g < msd_.groups() && std::isfinite(D); ++g) {
    Autocorrelation::LagSums rest = all;
    const Autocorrelation::LagSums one = msd_.lag_sums(g, g + 1);
    for (std::size_t l = 0; l < rest.c.size(); ++l) rest.c[l] -= one.c[l], rest.count[l] -= one.count[l];
    loo.push_back(read(rest, nullptr, nullptr));
  }
  const bool whole = covers(window) && std::isfinite(D) &&
                     std::all_of(loo.begin(), loo.end(), [](double v) { return std::isfinite(v); });
  // The groups' windows overlap (a group spans a strain unit, its lags reach 5): neighbouring
  // leave-one-out values are correlated, and the plain delete-one-group jackknife, taking them as
  // independent, made D's error too small (two seeds at I = 0.001, N = 10^4, differed by 5 of
  // them). The pseudo-values' series carries that correlation into the error (mean_error.hpp).
  const MeanError jk = whole && loo.size() >= 2 ? correlated_jackknife(D, loo) : MeanError{};
  const double se = whole && loo.size() >= 2 ? jk.stderr_ : NAN;
  if (!covers(window)) {
    o["D_over_d2gd"] = o["D_over_ell_d_gd"] = not_measured();
    record["transverse_diffusion"] = {{"groups", 0}};
    return;
  }
  o["D_over_d2gd"] = {{"value", or_null(whole ? D : NAN)},
                      {"stderr", or_null(se)},
                      {"n_eff", jk.n_effective},
                      {"groups", loo.size()},
                      {"tau_int_groups", jk.tau_int},
                      {"reliable", whole && jk.reliable},
                      {"method",
                       "delete-one-group jackknife over groups of 4 origins (a strain unit), its pseudo-values' "
                       "mean error with their correlation (mean_error.hpp)"}};
  // D / (ell d gammadot), with ell's error and D's combined as if independent
  const double l = number_at(o, {"vortex_size", "value"}), l_se = number_at(o, {"vortex_size", "stderr"});
  const double ratio = whole ? D / l : NAN;
  o["D_over_ell_d_gd"] = {{"value", or_null(ratio)},
                          {"stderr", or_null(std::abs(ratio) * std::hypot(se / D, l_se / l))},
                          {"n_eff", jk.n_effective},
                          {"reliable", false},  // the two errors are not independent
                          {"method", "D and the vortex size's relative errors in quadrature"}};
  // the MSD's local exponent over the fit range: 1 for diffusion
  std::vector<double> log_t, log_m;
  for (std::size_t k = fit_from; k < lags.size(); ++k)
    if (msd[k] > 0.0) log_t.push_back(std::log(lags[k])), log_m.push_back(std::log(msd[k]));
  record["transverse_diffusion"] = {{"lag_strain", lags},
                                    {"msd", msd},
                                    {"fit_from_strain", kFitFromStrain},
                                    {"fit_to_strain", kMaxLagStrain},
                                    {"log_slope", or_null(fitted_slope(log_t, log_m))},
                                    {"groups", loo.size()},
                                    {"origins_every_strain", static_cast<double>(origin_every_) * strain_per_sample_}};
}

nlohmann::json TransverseDiffusion::state() const {
  return {{"started_at_step", started_at_step_},
          {"steps_seen", steps_seen_},
          {"first_sample_step", first_sample_step_},
          {"height", height_.state()},
          {"msd", msd_.state()}};
}

void TransverseDiffusion::restore(const nlohmann::json& j) {
  started_at_step_ = j.at("started_at_step").get<std::int64_t>();
  steps_seen_ = j.at("steps_seen").get<std::int64_t>();
  first_sample_step_ = j.at("first_sample_step").get<std::int64_t>();
  height_.restore(j.at("height"));
  msd_.restore(j.at("msd"));
}

}  // namespace grainflow
