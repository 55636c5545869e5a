#include "grainflow/run/run_start.hpp"

#include "grainflow/run/paper_measurements.hpp"
#include "grainflow/run/run_checkpoint.hpp"
#include "grainflow/run/shear_preparation.hpp"

namespace grainflow {

namespace {

std::unique_ptr<MeasurementSet> measurements_for(const ShearRunSpec& spec, const Simulation& sim) {
  MeasurementPlan plan =
      plan_for(spec.inertial_number, spec.softness, sim.dt(), spec.samples_per_strain, spec.profile_bins);
  plan.tiles = spec.tiles;
  return paper_measurements(sim, plan);
}

}  // namespace

RunStart start_run(const ShearRunSpec& spec, const Progress& progress) {
  RunStart r;
  if (const std::optional<nlohmann::json> cp = read_checkpoint(spec)) {
    // (checkpoints before 2026-12-24 also hold the grains as a saved state: not needed)
    r.sim = restore_simulation(sim_params(spec), cp->at("simulation"));
    r.measurements = measurements_for(spec, *r.sim);
    r.measurements->restore(cp->at("measurement"));
    r.preparation = cp->at("preparation");
    r.k_done = cp->at("k").get<std::int64_t>();
    r.steps0 = cp->at("steps0").get<std::int64_t>();
    r.wall_before_s = cp->at("wall").get<double>();
    r.health = cp->at("health");
    if (progress) progress("resumed from " + spec.checkpoint + " at step " + std::to_string(r.k_done));
    return r;
  }
  r.sim = prepare_shear(spec, r.preparation, progress);
  r.steps0 = r.sim->steps();
  r.measurements = measurements_for(spec, *r.sim);
  return r;
}

}  // namespace grainflow
