#include "grainflow/run/run_record.hpp"

#include <cmath>
#include <ctime>

#include "grainflow/core/version.hpp"
#include "grainflow/run/cell_ringing.hpp"
#include "grainflow/run/control_limits.hpp"
#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/run/paper_measurements.hpp"
#include "grainflow/run/steady_window.hpp"
#include "grainflow/run/target_error_stop.hpp"

namespace grainflow {

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// what follows from the parameters, in the units of the record (t_i = d sqrt(rho/P) = 1)
nlohmann::json derived(const ShearRunSpec& spec, const Simulation& sim) {
  return {{"P", sim.params().pressure.target},
          {"d", 1.0},
          {"rho", sim.params().density},
          {"shear_rate", spec.inertial_number},
          {"dt", sim.dt()},
          {"damping_ratio", sim.law().zeta},
          {"kn", sim.law().kn},
          {"kt", sim.law().kt},
          {"pressure_response_time", response_time(spec)}};
}

nlohmann::json steady_state(const MeasurementSet& m, std::size_t cut) {
  const std::vector<double>& strain = m.series("strain");
  return {{"start_strain", cut < strain.size() ? nlohmann::json(strain[cut])
                           : strain.empty()    ? nlohmann::json(nullptr)  // a run shorter than one sample
                                               : nlohmann::json(strain.back())},
          {"start_sample", cut},
          {"samples", strain.size() - cut},
          {"criterion",
           std::string("MSER on sigma_yy/P, phi, F and dv_over_gd (White 1997); the latest of the four") +
               (m.has_series(kTileSeries) ? ", and no earlier than the tiles' copies came apart (tile_memory)" : "")},
          {"drift", drift_test(m, cut)}};
}

}  // namespace

nlohmann::json run_record(const ShearRunSpec& spec, const RunStart& start, const ShearOutcome& outcome) {
  const Simulation& sim = *start.sim;
  const MeasurementSet& m = *start.measurements;
  const bool adaptive = spec.target_error > 0.0;
  const std::int64_t shear_steps = sim.steps() - start.steps0;
  // the parts' reports over the steady window
  const std::size_t cut = steady_start(m);
  nlohmann::json out = measured_results(m, cut, response_strain_of(sim));
  const double worst =
      adaptive ? outcome.worst_relative_error : check_targets(out["observables"], 0.0, 0.0).worst_relative_error;
  // the run's own blocks
  out["schema"] = kRunSchema;
  out["parameters"] = run_parameters(spec);
  out["derived"] = derived(spec, sim);
  out["provenance"] = {{"version", kVersion},     {"commit", kGitCommit}, {"seed", spec.seed},
                       {"threads", spec.threads}, {"date", utc_now()},    {"compiler", __VERSION__}};
  out["preparation"] = start.preparation;
  out["steps"] = shear_steps;
  out["wall_s"] = outcome.wall_s;
  out["particle_steps_per_s"] = static_cast<double>(spec.n) * static_cast<double>(shear_steps) / outcome.wall_s;
  out["list_builds"] = sim.list_builds();
  out["health"] = outcome.health.report();
  out["steady_state"] = steady_state(m, cut);
  out["run_length"] = {
      {"sheared_strain", spec.inertial_number * sim.dt() * static_cast<double>(shear_steps)},
      {"target_error", adaptive ? nlohmann::json(spec.target_error) : nlohmann::json(nullptr)},
      {"target_error_psi", adaptive ? nlohmann::json(psi_target_error(spec)) : nlohmann::json(nullptr)},
      {"min_strain", adaptive ? spec.min_strain : spec.strain},
      {"max_strain", adaptive ? spec.max_strain : spec.strain},
      {"worst_relative_error", or_null(worst)},
      {"stopped_because", outcome.stopped_because}};
  out["measurement_wall_s"] = m.wall_seconds();
  out["measurement_fraction"] = m.wall_seconds() / outcome.wall_s;
  out["measurement_wall_s_by_part"] = m.wall_seconds_by_part();
  // after observables and derived: it reads Z, k_n, k_t and rho from them
  out["cell_ringing"] = cell_ringing(out, sim.box().lx());
  return out;
}

}  // namespace grainflow
