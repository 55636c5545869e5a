#include "grainflow/run/shear_preparation.hpp"

#include <algorithm>
#include <chrono>
#include <functional>

#include "grainflow/core/input_error.hpp"
#include "grainflow/run/blow_up.hpp"
#include "grainflow/sim/health_check.hpp"
#include "grainflow/sim/state_io.hpp"
#include "grainflow/sim/tiled_packing.hpp"

namespace grainflow {

namespace {
// A packing of spec.n grains made from a random gas and brought to rest at P by the spec's
// method, handed to the run's law and step; `prep_json` receives how
std::unique_ptr<Simulation> made_packing(const ShearRunSpec& spec, const SimParams& params, nlohmann::json& prep_json,
                                         const std::function<void(const std::string&)>& say) {
  std::unique_ptr<Simulation> sim;
  PackingSpec ps;
  ps.n = spec.n;
  ps.seed = spec.seed;
  ps.d_min = 1.0 - spec.polydispersity;
  ps.d_max = 1.0 + spec.polydispersity;
  ps.sizes = spec.size_sampling;
  ps.body = spec.grain_body;
  ps.law = spec.size_law;
  ps.aspect = spec.aspect;
  const bool fire = spec.preparation == PreparationMethod::Fire;
  if (fire) ps.initial_fraction = kFireInitialFraction;
  RandomGas gas = random_gas(ps, params.density);
  // compressed with the run's law, but with at least the dissipation of e = 0.5: a nearly
  // elastic packing takes ~1/(1-e) times longer to come to rest (an elastic frictionless one
  // took 706 t_i instead of ~30), and the sheared state forgets its packing (docs/model.md)
  SimParams prep_params = params;
  prep_params.contact.restitution = std::min(spec.restitution, kPreparationRestitution);
  if (fire) prep_params.steps_per_collision = std::min(spec.steps_per_collision, kFireStepsPerCollision);
  sim = std::make_unique<Simulation>(prep_params, std::move(gas.grains), gas.box);
  say((fire ? "bringing " : "compressing ") + std::to_string(spec.n) + " disks to rest at P" + (fire ? " (FIRE)" : ""));
  CompressionReport rep;
  try {
    rep = compress_to_pressure(*sim, 2000.0, health_limits(spec),
                               spec.counters ? &spec.counters->preparation_steps : nullptr, spec.preparation);
  } catch (const SimulationError& e) {
    stop_blown_up(*sim, spec, std::string("during the preparation (") + to_string(spec.preparation) + "): " + e.what());
  }
  // hand the packing to the run's law and time step
  if (prep_params.contact.restitution != params.contact.restitution ||
      prep_params.steps_per_collision != params.steps_per_collision) {
    SavedState packed = state_from_json(state_to_json(*sim, {}), "the compressed packing");
    const double t = sim->time(), strain = sim->strain();
    const std::int64_t steps = sim->steps();
    sim = std::make_unique<Simulation>(params, std::move(packed.grains), packed.box);
    restore_history(*sim, packed);
    sim->set_time(t, steps, strain);
  }
  prep_json = {{"source", fire ? "random sequential addition + isotropic compression with FIRE"
                               : "random sequential addition + isotropic compression"},
               {"time", rep.time},
               {"steps", rep.steps},
               {"solid_fraction", rep.solid_fraction},
               {"sigma_xx_over_P", rep.sigma_xx_over_P},
               {"sigma_yy_over_P", rep.sigma_yy_over_P},
               {"kinetic_energy_per_grain", rep.kinetic_energy_per_grain},
               {"free_spin_energy_per_grain", rep.free_spin_energy_per_grain},
               {"rms_force_over_Pd", rep.rms_force_over_Pd},
               {"converged", rep.converged},
               {"restitution", prep_params.contact.restitution}};
  if (fire) {
    prep_json["nc"] = prep_params.steps_per_collision;
    prep_json["fire_stops"] = rep.fire_stops;
  }
  return sim;
}

// The packing of spec.preparation_grains() grains made so, then repeated tiles x tiles times
// (sim/tiled_packing.hpp); `prep_json` holds the tile's report and the copies' own stresses
std::unique_ptr<Simulation> tiled_packing(const ShearRunSpec& spec, const SimParams& params, nlohmann::json& prep_json,
                                          const std::function<void(const std::string&)>& say) {
  ShearRunSpec tile_spec = spec;
  tile_spec.n = spec.preparation_grains();
  tile_spec.tiles = 1;
  nlohmann::json tile_json;
  const std::unique_ptr<Simulation> tile = made_packing(tile_spec, params, tile_json, say);
  SavedState tiled =
      tiled_state(state_from_json(state_to_json(*tile, {}), "the tile"), spec.tiles, kTileJitter, spec.seed);
  auto sim = std::make_unique<Simulation>(params, std::move(tiled.grains), tiled.box);
  restore_history(*sim, tiled);
  sim->set_time(tiled.time, tiled.steps, tiled.strain);
  sim->refresh();  // the forces with the springs just restored
  const Stress st = sim->stress();
  const double target = params.pressure.target;
  prep_json = tile_json;
  prep_json["source"] = tile_json["source"].get<std::string>() + ", repeated " + std::to_string(spec.tiles) + " x " +
                        std::to_string(spec.tiles) + " times";
  prep_json["tiles"] = spec.tiles;
  prep_json["tile_grains"] = tile_spec.n;
  prep_json["tile_jitter"] = kTileJitter;
  prep_json["tile"] = {{"sigma_xx_over_P", tile_json["sigma_xx_over_P"]},
                       {"sigma_yy_over_P", tile_json["sigma_yy_over_P"]},
                       {"rms_force_over_Pd", tile_json["rms_force_over_Pd"]}};
  // the copies' own state, the jitter's effect included (instantaneous, not a window's mean)
  prep_json["sigma_xx_over_P"] = st.xx / target;
  prep_json["sigma_yy_over_P"] = st.yy / target;
  prep_json["rms_force_over_Pd"] = rms_net_force(*sim) / target;
  prep_json["solid_fraction"] = sim->solid_fraction();
  say("repeated the packing " + std::to_string(spec.tiles) + " x " + std::to_string(spec.tiles) +
      " times: " + std::to_string(spec.n) + " grains");
  return sim;
}
}  // namespace

std::unique_ptr<Simulation> prepare_shear(const ShearRunSpec& spec, nlohmann::json& prep_json,
                                          const Progress& progress) {
  spec.validate();
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const SimParams params = sim_params(spec);
  // the packing at P: loaded if given and compatible, else made and compressed
  const auto t_prep = std::chrono::steady_clock::now();
  std::unique_ptr<Simulation> sim;
  if (!spec.prepared_in.empty()) {
    SavedState saved = state_from_json(read_json_file(spec.prepared_in, "--prepared-in"), spec.prepared_in);
    if (saved.made_with != packing_key(spec))
      throw InputError("--prepared-in", spec.prepared_in + " was made with " + saved.made_with.dump() +
                                            ", this run needs " + packing_key(spec).dump());
    sim = std::make_unique<Simulation>(params, std::move(saved.grains), saved.box);
    restore_history(*sim, saved);
    if (const HealthCheck h = check_health(*sim, health_limits(spec)); !h.problem.empty())
      throw InputError("--prepared-in", spec.prepared_in + ": " + h.problem);
    prep_json = {{"source", spec.prepared_in}};
    say("loaded packing " + spec.prepared_in);
  } else {
    if (!spec.prepared_out.empty()) require_writable(spec.prepared_out, "--prepared-out");
    sim = spec.tiles > 1 ? tiled_packing(spec, params, prep_json, say) : made_packing(spec, params, prep_json, say);
    if (!spec.prepared_out.empty()) {
      write_file_atomically(spec.prepared_out, state_to_json(*sim, packing_key(spec)).dump(), "--prepared-out");
      say("saved packing " + spec.prepared_out);
    }
  }
  prep_json["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prep).count();
  if (sim->particles().size() != spec.n) throw InputError("--prepared-in", "holds a different number of grains");
  start_shear(*sim, spec.inertial_number, response_time(spec), spec.start_from_rest);
  return sim;
}

}  // namespace grainflow
