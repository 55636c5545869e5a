#include "grainflow/run/persistence.hpp"

#include <cmath>

#include "grainflow/measure/mean_error.hpp"
#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/sim/measurement_threads.hpp"

namespace grainflow {

std::vector<SpectralPeak> psi_oscillations(const std::vector<double>& psi, double dt) {
  const double longest = dt * static_cast<double>(psi.size() > 0 ? psi.size() - 1 : 0);
  std::vector<SpectralPeak> peaks = oscillations(psi, dt, 4.0 * dt, 0.5 * longest);
  std::erase_if(peaks, [](const SpectralPeak& p) { return p.weight < kRingingPeakWeight; });
  return peaks;
}

namespace {
// psi from lag sums: each lag over its own origins, over lag 0's
std::vector<double> psi_of(const Autocorrelation::LagSums& s) {
  std::vector<double> out;
  if (s.count.empty() || s.count[0] <= 0.0 || s.c[0] == 0.0) return out;
  const double c0 = s.c[0] / s.count[0];
  for (std::size_t l = 0; l < s.c.size() && s.count[l] > 0.0; ++l) out.push_back(s.c[l] / s.count[l] / c0);
  return out;
}
}  // namespace

nlohmann::json psi_ringing(const Autocorrelation& psi, std::size_t first_group, double dt) {
  const std::size_t groups = psi.groups();
  const Autocorrelation::LagSums all = psi.lag_sums(first_group, groups);
  const std::vector<SpectralPeak> peaks = psi_oscillations(psi_of(all), dt);
  if (peaks.empty()) return {{"found", false}};
  double weight_all = 0.0;
  nlohmann::json listed = nlohmann::json::array();
  for (const SpectralPeak& p : peaks) {
    weight_all += p.weight;
    listed.push_back({{"period", p.period}, {"weight", p.weight}});
  }
  // the delete-one-group replicates: each of the whole's peaks read again inside its band
  std::vector<double> periods, weights, weights_all;
  bool every_replicate = true;
  for (std::size_t g = first_group; g < groups && every_replicate; ++g) {
    Autocorrelation::LagSums rest = all;
    const Autocorrelation::LagSums one = psi.lag_sums(g, g + 1);
    for (std::size_t l = 0; l < rest.c.size(); ++l) rest.c[l] -= one.c[l], rest.count[l] -= one.count[l];
    const std::vector<double> psi_rest = psi_of(rest);
    double sum = 0.0;
    for (std::size_t k = 0; k < peaks.size(); ++k) {
      const SpectralPeak r = oscillation_near(psi_rest, dt, peaks[k]);
      sum += r.found ? r.weight : 0.0;  // a weak peak a replicate lacks counts as none
      if (k == 0) {
        every_replicate = r.found;  // the strongest's errors need it in every replicate
        periods.push_back(r.period), weights.push_back(r.weight);
      }
    }
    weights_all.push_back(sum);
  }
  // psi's groups overlap in time (an origin's lags reach 3 groups on), so the pseudo-values are
  // a correlated series: correlated_jackknife counts that, as for the diffusion's MSD
  auto jackknife = [&](double estimate, const std::vector<double>& loo) -> nlohmann::json {
    if (!every_replicate || loo.size() < 4) return nullptr;
    return or_null(correlated_jackknife(estimate, loo).stderr_);
  };
  const SpectralPeak& strongest = peaks.front();
  const nlohmann::json weight_se = jackknife(strongest.weight, weights);
  return {{"found", true},
          // a peak whose weight is not 3 of its errors above zero is the spectrum's noise
          {"significant", weight_se.is_number() && strongest.weight > kSignificantRinging * weight_se.get<double>()},
          {"period", strongest.period},
          {"period_stderr", jackknife(strongest.period, periods)},
          {"weight", strongest.weight},
          {"weight_stderr", weight_se},
          {"band", {strongest.band_low_period, strongest.band_high_period}},
          {"weight_all_peaks", weight_all},
          {"weight_all_peaks_stderr", jackknife(weight_all, weights_all)},
          {"peaks", listed},
          {"method", "peaks of psi's cosine transform (Hann-tapered) between 4 lags and half the longest lag, each "
                     "of weight at least 0.01; weight: a peak's share of psi(0), a Lorentzian's height above a "
                     "straight baseline times its half width; period and weight of the strongest; errors by the "
                     "delete-one-group jackknife over the origin groups, their overlap in time counted"}};
}

Persistence::Persistence(const Simulation& sim, const MeasurementPlan& plan)
    : plan_(plan),
      gd_(sim.box().shear_rate()),
      dt_of_step_(sim.dt()),
      psi_(sim.particles().size(), plan.psi_max_lag, plan.psi_origin_every, plan.psi_group_size),
      vy_by_id_(sim.particles().size(), 0.0) {}

void Persistence::sample(const Simulation& sim) {
  const Particles& p = sim.particles();
  const int threads = measurement_threads(sim);
  const auto n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long k = 0; k < n; ++k) vy_by_id_[p.id[k]] = p.vy[k];  // follow grains, not slots
  psi_.add(vy_by_id_, threads);
}

std::size_t Persistence::first_group(const SteadyWindow& window) const {
  if (window.first == 0) return 0;
  for (std::size_t g = 0; g < psi_.groups(); ++g) {
    const std::size_t s = psi_.group_start(g);
    // psi sample s is taken after step (s + 1) of every steps_per_psi_sample
    const auto step_of_s = static_cast<std::int64_t>(s + 1) * plan_.steps_per_psi_sample;
    if (s < psi_.samples() && step_of_s >= window.first_step) return g;
  }
  return psi_.groups();
}

void Persistence::report(const SteadyWindow& window, nlohmann::json& record) const {
  // velocity persistence from the origin groups that start in the steady state
  const std::size_t g0 = first_group(window);
  const double dt_psi = static_cast<double>(plan_.steps_per_psi_sample) * dt_of_step_;
  const std::vector<double> psi = psi_.psi(g0, psi_.groups());
  const PersistenceTime pt = persistence_time(psi, dt_psi, plan_.psi_window);
  std::vector<double> group_psi;
  for (std::size_t g = g0; g < psi_.groups(); ++g) {
    const PersistenceTime one = persistence_time(psi_.psi(g, g + 1), dt_psi, plan_.psi_window);
    if (one.converged && one.psi_time > 0.0) group_psi.push_back(one.psi_time * gd_);
  }
  const MeanError gb = mean_error(group_psi);
  const bool have_psi = pt.converged && pt.psi_time > 0.0;
  record["observables"]["Psi_gd"] = {
      {"value", have_psi ? nlohmann::json(pt.psi_time * gd_) : nlohmann::json(nullptr)},
      {"stderr", group_psi.size() >= 4 ? nlohmann::json(gb.stderr_) : nlohmann::json(nullptr)},
      {"n_eff", gb.n_effective},
      {"tau_int_samples", gb.tau_int},
      {"reliable", group_psi.size() >= 4 && gb.reliable}};
  std::vector<double> lag(psi.size());
  for (std::size_t k = 0; k < psi.size(); ++k) lag[k] = static_cast<double>(k) * dt_psi;
  nlohmann::json sens;
  for (double c : {3.0, 5.0, 8.0})
    sens[std::to_string(static_cast<int>(c))] = persistence_time(psi, dt_psi, c).psi_time * gd_;
  record["psi"] = {{"dt", dt_psi},
                   {"t", lag},
                   {"psi", psi},
                   {"window_c", plan_.psi_window},
                   {"window_within_data", pt.window_within_data},
                   {"converged", pt.converged},
                   {"Psi_gd_first_zero", pt.first_zero_time * gd_},
                   {"Psi_gd_by_window_c", sens},
                   {"resolution_over_Psi", have_psi ? nlohmann::json(dt_psi / pt.psi_time) : nlohmann::json(nullptr)},
                   {"groups", group_psi.size()},
                   {"ringing", psi_ringing(psi_, g0, dt_psi)}};
}

nlohmann::json Persistence::state() const { return {{"psi", psi_.state()}}; }

void Persistence::restore(const nlohmann::json& j) { psi_.restore(j.at("psi")); }

}  // namespace grainflow
