#include "grainflow/run/persistence.hpp"

#include "grainflow/measure/mean_error.hpp"
#include "grainflow/run/psi_ringing.hpp"
#include "grainflow/sim/measurement_threads.hpp"

namespace grainflow {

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
