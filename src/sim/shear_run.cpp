#include "grainflow/sim/shear_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <numbers>
#include <string>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/stop_request.hpp"
#include "grainflow/core/version.hpp"
#include "grainflow/measure/steady_state.hpp"
#include "grainflow/sim/flow_measurement.hpp"
#include "grainflow/sim/health_check.hpp"
#include "grainflow/sim/preparation.hpp"
#include "grainflow/sim/snapshot.hpp"
#include "grainflow/sim/state_io.hpp"

namespace grainflow {

namespace {

void require_range(const char* flag, double v, double lo, double hi, bool lo_open, const char* unit = "") {
  const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    char msg[256];
    std::snprintf(msg, sizeof msg, "must be in %s%g, %g]%s%s (got %g)", lo_open ? "(" : "[", lo, hi, *unit ? " " : "",
                  unit, v);
    throw InputError(std::string("--") + flag, msg);
  }
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// what a prepared packing depends on: reuse is refused if any differs
// (the run's parameters that are fixed before shearing starts)
nlohmann::json packing_key(const ShearRunSpec& s) {
  const nlohmann::json all = run_parameters(s);
  nlohmann::json key;
  for (const char* k :
       {"N", "K", "seed", "polydispersity", "size_sampling", "restitution", "friction", "kt_over_kn", "nc", "skin"})
    key[k] = all.at(k);
  for (const char* k :
       {"aspect", "grain_body", "size_law", "damping", "dashpot", "tangential_damping", "rolling_friction"})
    if (all.contains(k)) key[k] = all.at(k);
  return key;
}

SimParams sim_params(const ShearRunSpec& spec) {
  SimParams params;
  params.contact.softness = spec.softness;
  params.contact.restitution = spec.restitution;
  params.contact.friction = spec.friction;
  params.contact.kt_over_kn = spec.kt_over_kn;
  // the variant: the reduced mass of two grains of the mean diameter d = 1
  params.contact.clipped = !spec.unclipped_dashpot;
  params.contact.tangential_damping = spec.tangential_damping;
  params.contact.rolling_friction = spec.rolling_friction;
  if (spec.single_damping) params.contact.single_damping_mass = 0.5 * grain_mass(spec.grain_body, 0.5, params.density);
  params.steps_per_collision = spec.steps_per_collision;
  params.skin = spec.skin;
  params.threads = spec.threads;
  params.min_grains_per_thread = spec.min_grains_per_thread;
  params.mean_flow_follows_height = !spec.positions_only_rescale;
  return params;
}

// where a blown-up run leaves its state: the given path, else beside its checkpoint
std::string failure_state_path(const ShearRunSpec& s) {
  if (!s.failure_state.empty()) return s.failure_state;
  return s.checkpoint.empty() ? std::string() : s.checkpoint + ".failed.json";
}

}  // namespace

void ShearRunSpec::validate() const {
  // outside the dense, rigid regime of the paper's model no steady state was found (docs/robustness.md)
  if (!(inertial_number > kMaxInertialNumber)) require_range("I", inertial_number, 0.0, kMaxInertialNumber, true);
  if (!(softness > kMaxSoftness)) require_range("K", softness, 0.0, kMaxSoftness, true);
  if (inertial_number > kMaxInertialNumber) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "must be at most %g (got %g): above it the shear time 1/gammadot is shorter than the inertial time "
                  "t_i, outside the dense regime t_c < t_i < 1/gammadot of the paper's model; at N = 1000 I = 1.5 is a "
                  "dense gas (phi 0.42) and at I = 3 and 10 the cell dilates without a steady state until collisions "
                  "overlap grains by 0.3 d (docs/robustness.md)",
                  kMaxInertialNumber, inertial_number);
    throw InputError("--I", msg);
  }
  if (softness > kMaxSoftness) {
    char msg[300];
    std::snprintf(msg, sizeof msg,
                  "must be at most %g (got %g): softer grains leave the rigid limit K = P d/k_n << 1 of the paper's "
                  "model; at K = 0.1 the compression alone overlaps grains by a quarter of their diameter "
                  "(docs/robustness.md)",
                  kMaxSoftness, softness);
    throw InputError("--K", msg);
  }
  if (inertial_number * std::sqrt(softness) > kMaxCollisionShear) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "with --I %g: t_c gammadot = I sqrt(K) = %.3g must be at most %g (got K = %g): a collision must be "
                  "short against the shear time (t_c << 1/gammadot); at 0.09 impacts overlap grains by 0.22 d and at "
                  "0.1 and above the runs blew up (docs/robustness.md)",
                  inertial_number, inertial_number * std::sqrt(softness), kMaxCollisionShear, softness);
    throw InputError("--K", msg);
  }
  if (n < 2 || n > 10000000) throw InputError("--N", "must be in [2, 1e7] grains (got " + std::to_string(n) + ")");
  require_range("polydispersity", polydispersity, 0.0, 0.9, false, "(size ratio up to 19)");
  require_range("aspect", aspect, 0.1, 10.0, false, "(Lx / Ly)");
  require_range("skin", skin, 0.0, 2.0, true, "[d]");
  if (single_damping) (void)smallest_pair_collision_time(*this);  // refuses an overdamped lightest pair
  if (n < smallest_grain_count(*this)) {
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "must be at least %zu grains for polydispersity %g and skin %g (got %zu): the periodic cell "
                  "must stay wider than twice the pair reach 2 r_max + skin up to a solid fraction of %g",
                  smallest_grain_count(*this), polydispersity, skin, n, kDensestFraction);
    throw InputError("--N", msg);
  }
  require_range("strain", strain, 0.0, 1e7, true, "strain units");
  if (threads < 1 || threads > 1024)
    throw InputError("--threads", "must be in [1, 1024] (got " + std::to_string(threads) + ")");
  if (!(steps_per_collision >= kMinStepsPerCollision && steps_per_collision <= 1e5)) {
    // velocity Verlet on a linear spring is stable for omega dt < 2, i.e. n_c > pi/2 for one
    // pair; a sheared packing is measured to blow up at n_c = 1.5 and to hold at 1.75
    // (HealthCheck test): 5 keeps a margin of 2.5 (docs/robustness.md)
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "must be in [%g, 1e5] (got %g): dt = t_c/nc must not exceed t_c/%g = %.3g t_i at K = %g, the "
                  "stability limit with a margin of 2.5 (docs/robustness.md)",
                  kMinStepsPerCollision, steps_per_collision, kMinStepsPerCollision,
                  smallest_pair_collision_time(*this) / kMinStepsPerCollision, softness);
    throw InputError("--nc", msg);
  }
  require_range("e", restitution, kMinRestitution, 1.0, false);
  require_range("mu", friction, 0.0, 10.0, false);
  require_range("kt-ratio", kt_over_kn, 0.0, 1.0, false);
  require_range("tangential-damping", tangential_damping, 0.0, 1.0, false, "gamma_t / gamma_n");
  require_range("rolling-friction", rolling_friction, 0.0, 1.0, false, "mu_r");
  if (rolling_friction > 0.0 && !(friction > 0.0 && kt_over_kn > 0.0))
    throw InputError("--rolling-friction",
                     "needs --mu > 0 and --kt-ratio > 0: the rolling spring has the stiffness k_t");
  require_range("max-overlap", max_overlap, 0.0, 1.0, true, "of the smaller diameter");
  require_range("pressure-response", response_strain, 0.0, 1e3, true, "strain units");
  if (response_time_max != 0.0)
    require_range("pressure-response-max-time", response_time_max, 0.0, 1e6, true, "t_i (0: no cap)");
  require_range("samples-per-strain", samples_per_strain, 0.0, 1e4, true);
  require_range("checkpoint-interval", checkpoint_interval_s, 0.0, 1e7, false, "s");
  require_range("wall-limit", wall_limit_s, 0.0, 1e9, false, "s (0: none)");
  if (target_error != 0.0) {
    require_range("target-error", target_error, 0.0, 1.0, true);
    if (target_error_psi != 0.0)
      require_range("target-error-psi", target_error_psi, 0.0, 1.0, true, "(0: --target-error)");
    require_range("min-strain", min_strain, 0.0, 1e7, true, "strain units");
    require_range("max-strain", max_strain, min_strain, 1e7, false, "strain units (>= --min-strain)");
  }
  if (profile_bins < 2 || profile_bins > 1000) throw InputError("--profile-bins", "must be in [2, 1000]");
}

std::size_t smallest_grain_count(const ShearRunSpec& s) {
  // the Verlet list needs the cell wider than twice the pair reach (one image of a pair in range); its
  // side at solid fraction phi is sqrt(N <A> / phi), <A> = pi/4 (1 + w^2/3) for uniform diameters
  const double w = s.polydispersity;
  const double reach = (1.0 + w) + s.skin;
  // (uniform in area: <d^2> = ((1 - w)^2 + (1 + w)^2) / 2 = 1 + w^2)
  const double mean_area =
      std::numbers::pi / 4.0 * (s.size_law == SizeLaw::UniformArea ? 1.0 + w * w : 1.0 + w * w / 3.0);
  // the shorter side is sqrt(area / max(aspect, 1 / aspect))
  const double elongation = std::max(s.aspect, 1.0 / s.aspect);
  return static_cast<std::size_t>(std::floor(4.0 * reach * reach * kDensestFraction * elongation / mean_area)) + 1;
}

double response_time(const ShearRunSpec& s) {
  const double tau = s.response_strain / s.inertial_number;  // t_i = 1, so gammadot = I
  return s.response_time_max > 0.0 ? std::min(tau, s.response_time_max) : tau;
}

double smallest_pair_collision_time(const ShearRunSpec& s) {
  const SimParams p = sim_params(s);
  const double d_min = 1.0 - s.polydispersity;
  const double m = grain_mass(s.grain_body, 0.5 * d_min, p.density);
  return make_contact_law(p.contact).contact_duration(0.5 * m);  // two equal disks: m_eff = m / 2
}

nlohmann::json run_parameters(const ShearRunSpec& s) {
  nlohmann::json j = {{"I", s.inertial_number},
                      {"K", s.softness},
                      {"N", s.n},
                      {"strain", s.strain},
                      {"seed", s.seed},
                      {"samples_per_strain", s.samples_per_strain},
                      {"nc", s.steps_per_collision},
                      {"skin", s.skin},
                      {"restitution", s.restitution},
                      {"friction", s.friction},
                      {"kt_over_kn", s.kt_over_kn},
                      {"polydispersity", s.polydispersity},
                      {"size_sampling", to_string(s.size_sampling)},
                      {"pressure_response_strain", s.response_strain},
                      {"target_error", s.target_error},
                      {"min_strain", s.min_strain},
                      {"max_strain", s.max_strain}};
  // the homogeneity diagnostics only when set, so that the keys of existing records stay valid
  if (s.aspect != 1.0) j["aspect"] = s.aspect;
  if (s.start_from_rest) j["start_from_rest"] = true;
  if (s.positions_only_rescale) j["positions_only_rescale"] = true;
  // the run-length and control options added for the paper grid (issue 16), likewise
  if (s.response_time_max > 0.0) j["pressure_response_max_time"] = s.response_time_max;
  if (s.target_error_psi > 0.0) j["target_error_psi"] = s.target_error_psi;
  // the model variants of issue 21, likewise only when not the standard model's
  if (s.grain_body != GrainBody::Disk) j["grain_body"] = to_string(s.grain_body);
  if (s.size_law != SizeLaw::UniformDiameter) j["size_law"] = to_string(s.size_law);
  if (s.single_damping) j["damping"] = "single";
  if (s.unclipped_dashpot) j["dashpot"] = "unclipped";
  if (s.tangential_damping > 0.0) j["tangential_damping"] = s.tangential_damping;
  if (s.rolling_friction > 0.0) j["rolling_friction"] = s.rolling_friction;
  return j;
}

static HealthLimits health_limits(const ShearRunSpec& s) {
  HealthLimits h;
  h.max_overlap = s.max_overlap;
  return h;
}

// A blown-up run: its state is saved for inspection and the diagnostic thrown; no result is written.
[[noreturn]] static void stop_blown_up(const Simulation& sim, const ShearRunSpec& spec, const std::string& why) {
  const std::string path = failure_state_path(spec);
  std::string saved = "; no state saved (give a checkpoint or failure-state path)";
  if (!path.empty()) {
    nlohmann::json j = state_to_json(sim, run_parameters(spec));  // non-finite numbers are written as null
    j["failure"] = {{"diagnosis", why}, {"step", sim.steps()}, {"time", sim.time()}, {"strain", sim.strain()}};
    try {
      write_file_atomically(path, j.dump(), "failure state");
      saved = "; state saved to " + path;
    } catch (const std::exception& e) {
      saved = std::string("; the state could not be saved: ") + e.what();
    }
  }
  throw SimulationError("the run blew up: " + why + saved + "; no result written (docs/robustness.md)");
}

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
    PackingSpec ps;
    ps.n = spec.n;
    ps.seed = spec.seed;
    ps.d_min = 1.0 - spec.polydispersity;
    ps.d_max = 1.0 + spec.polydispersity;
    ps.sizes = spec.size_sampling;
    ps.body = spec.grain_body;
    ps.law = spec.size_law;
    ps.aspect = spec.aspect;
    RandomGas gas = random_gas(ps, params.density);
    // compressed with the run's law, but with at least the dissipation of e = 0.5: a nearly
    // elastic packing takes ~1/(1-e) times longer to come to rest (an elastic frictionless one
    // took 706 t_i instead of ~30), and the sheared state forgets its packing (docs/model.md)
    SimParams prep_params = params;
    prep_params.contact.restitution = std::min(spec.restitution, kPreparationRestitution);
    sim = std::make_unique<Simulation>(prep_params, std::move(gas.grains), gas.box);
    say("compressing " + std::to_string(spec.n) + " disks to P");
    CompressionReport rep;
    try {
      rep = compress_to_pressure(*sim, 2000.0, health_limits(spec),
                                 spec.counters ? &spec.counters->preparation_steps : nullptr);
    } catch (const SimulationError& e) {
      stop_blown_up(*sim, spec, std::string("during compression: ") + e.what());
    }
    if (prep_params.contact.restitution != params.contact.restitution) {  // hand the packing to the run's law
      SavedState packed = state_from_json(state_to_json(*sim, {}), "the compressed packing");
      const double t = sim->time(), strain = sim->strain();
      const std::int64_t steps = sim->steps();
      sim = std::make_unique<Simulation>(params, std::move(packed.grains), packed.box);
      restore_history(*sim, packed);
      sim->set_time(t, steps, strain);
    }
    prep_json = {{"source", "random sequential addition + isotropic compression"},
                 {"time", rep.time},
                 {"steps", rep.steps},
                 {"solid_fraction", rep.solid_fraction},
                 {"sigma_xx_over_P", rep.sigma_xx_over_P},
                 {"sigma_yy_over_P", rep.sigma_yy_over_P},
                 {"kinetic_energy_per_grain", rep.kinetic_energy_per_grain},
                 {"free_spin_energy_per_grain", rep.free_spin_energy_per_grain},
                 {"converged", rep.converged},
                 {"restitution", prep_params.contact.restitution}};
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

inline constexpr const char* kCheckpointFormat = "grainflow.checkpoint/1";

nlohmann::json run_shear(const ShearRunSpec& spec, const Progress& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const double gd = spec.inertial_number;  // I = gammadot t_i with t_i = d sqrt(rho/P) = 1
  const SimParams params = sim_params(spec);
  if (spec.counters) {  // a new run: nothing done yet (runs_done counts on)
    spec.counters->preparation_steps.store(0, std::memory_order_relaxed);
    spec.counters->shear_steps.store(0, std::memory_order_relaxed);
    spec.counters->shear_steps_max.store(0, std::memory_order_relaxed);
  }
  nlohmann::json prep_json;
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<FlowMeasurement> meas_ptr;
  std::int64_t k0 = 0, steps0 = 0;
  double wall_before = 0.0;
  nlohmann::json health_before;  // the worst health readings before a checkpoint
  // a checkpoint of this very run (same version and parameters) is resumed; anything else is refused
  const nlohmann::json key = {
      {"format", kCheckpointFormat}, {"version", kVersion}, {"parameters", run_parameters(spec)}};
  if (!spec.checkpoint.empty() && std::filesystem::exists(spec.checkpoint)) {
    nlohmann::json cp;
    try {
      std::ifstream in(spec.checkpoint, std::ios::binary);
      cp = nlohmann::json::from_cbor(std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {}));
    } catch (const nlohmann::json::exception& e) {
      throw InputError("checkpoint", spec.checkpoint + " is not a readable checkpoint (" + e.what() +
                                         "); delete it to start the run afresh");
    }
    if (cp.value("key", nlohmann::json()) != key)
      throw InputError("checkpoint", spec.checkpoint + " was written by another version or for other parameters (" +
                                         cp.value("key", nlohmann::json()).dump() + "); delete it to start afresh");
    SavedState grains = state_from_json(cp.at("grains"), spec.checkpoint);
    sim = std::make_unique<Simulation>(params, std::move(grains.grains), grains.box);
    sim->restore_exact_state(cp.at("simulation"));
    meas_ptr = std::make_unique<FlowMeasurement>(
        *sim, plan_for(spec.inertial_number, spec.softness, sim->dt(), spec.samples_per_strain, spec.profile_bins));
    meas_ptr->restore(cp.at("measurement"));
    prep_json = cp.at("preparation");
    k0 = cp.at("k").get<std::int64_t>();
    steps0 = cp.at("steps0").get<std::int64_t>();
    wall_before = cp.at("wall").get<double>();
    health_before = cp.at("health");
    say("resumed from " + spec.checkpoint + " at step " + std::to_string(k0));
  } else {
    sim = prepare_shear(spec, prep_json, progress);
    steps0 = sim->steps();
    meas_ptr = std::make_unique<FlowMeasurement>(
        *sim, plan_for(spec.inertial_number, spec.softness, sim->dt(), spec.samples_per_strain, spec.profile_bins));
  }
  FlowMeasurement& meas = *meas_ptr;

  // shear, measuring as the paper does; with a target error the run stops once F,
  // dv_over_gd, A and Psi_gd all have relative errors below it (within [min, max] strain)
  const double dt = sim->dt();
  const double P = params.pressure.target;
  const bool adaptive = spec.target_error > 0.0;
  const double psi_target = spec.target_error_psi > 0.0 ? spec.target_error_psi : spec.target_error;
  const double min_strain = adaptive ? spec.min_strain : spec.strain;
  const double max_strain = adaptive ? spec.max_strain : spec.strain;
  const auto steps_for = [&](double strain) { return static_cast<std::int64_t>(std::ceil(strain / (gd * dt))); };
  say("shearing at I = " + std::to_string(spec.inertial_number) + ", dt = " + std::to_string(dt) + ", " +
      std::to_string(steps_for(max_strain)) + " steps at most");
  if (spec.counters) {
    spec.counters->shear_steps.store(k0, std::memory_order_relaxed);
    spec.counters->shear_steps_max.store(steps_for(max_strain), std::memory_order_relaxed);
  }
  const auto t_shear = std::chrono::steady_clock::now();
  auto last_checkpoint = t_shear;
  std::string stop_reason = adaptive ? "max_strain reached" : "strain reached";
  double reached_error = NAN;
  const std::int64_t check_every = std::max<std::int64_t>(1, steps_for(1.0));  // check once per strain unit
  // blow-up checks every 500 steps (an unstable mode grows over tens of steps, a pass over the
  // list costs about one force evaluation, so this is 0.2%); NaNs are caught in every step
  constexpr std::int64_t kHealthEvery = 500;
  const HealthLimits limits = health_limits(spec);
  HealthCheck worst;
  if (!health_before.is_null()) {
    worst.overlap = {health_before[0].get<double>(), health_before[1].get<std::uint32_t>(),
                     health_before[2].get<std::uint32_t>()};
    worst.kinetic_stress = health_before[3].get<double>();
  }
  try {
    for (std::int64_t k = k0 + 1; k <= steps_for(max_strain); ++k) {
      sim->step();
      meas.after_step(*sim);
      if (k % kHealthEvery == 0) {
        const HealthCheck h = check_health(*sim, limits);
        if (!h.problem.empty()) throw SimulationError(h.problem);
        if (h.overlap.fraction > worst.overlap.fraction) worst.overlap = h.overlap;
        worst.kinetic_stress = std::max(worst.kinetic_stress, h.kinetic_stress);
      }
      if (spec.counters && k % 16 == 0) spec.counters->shear_steps.store(k, std::memory_order_relaxed);
      if (spec.progress && k % 1024 == 0)
        spec.progress->store(static_cast<double>(k) / static_cast<double>(steps_for(max_strain)));
      if (adaptive && k >= steps_for(min_strain) && k % check_every == 0) {
        const TargetCheck t = meas.check_targets(meas.steady_start(), spec.target_error, psi_target);
        reached_error = t.worst_relative_error;
        if (t.met) {
          stop_reason = "target_error reached";
          break;
        }
      }
      // the full state, between two steps, every checkpoint_interval_s of wall time (and at the
      // wall limit, which then stops the run)
      const bool signalled = k % 64 == 0 && stop_requested().load();
      const bool out_of_time =
          signalled ||
          (spec.wall_limit_s > 0.0 && k % 64 == 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t_shear).count() >= spec.wall_limit_s);
      if (!spec.checkpoint.empty() && k % 64 == 0 &&
          (out_of_time || std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
                              spec.checkpoint_interval_s)) {
        const double wall_now =
            wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_shear).count();
        const nlohmann::json cp = {
            {"key", key},
            {"k", k},
            {"steps0", steps0},
            {"wall", wall_now},
            {"preparation", prep_json},
            {"grains", state_to_json(*sim, {})},
            {"simulation", sim->exact_state()},
            {"measurement", meas.state()},
            {"health", {worst.overlap.fraction, worst.overlap.id_i, worst.overlap.id_j, worst.kinetic_stress}}};
        const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(cp);
        write_file_atomically(spec.checkpoint, std::string(bytes.begin(), bytes.end()), "checkpoint");
        last_checkpoint = std::chrono::steady_clock::now();
      }
      if (out_of_time)
        throw RunInterrupted(
            std::string(signalled ? "stopped by a signal" : "wall limit reached") + " at step " + std::to_string(k) +
            (spec.checkpoint.empty() ? " (no checkpoint: the work is lost)" : "; checkpoint " + spec.checkpoint));
    }
  } catch (const SimulationError& e) {
    stop_blown_up(*sim, spec, e.what());
  }
  const double wall = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_shear).count();
  const std::int64_t shear_steps = sim->steps() - steps0;
  if (spec.counters) spec.counters->runs_done.fetch_add(1, std::memory_order_relaxed);
  if (!spec.checkpoint.empty()) std::filesystem::remove(spec.checkpoint);  // the run is complete
  if (!spec.snapshot.empty()) write_snapshot(*sim, spec.snapshot);
  const std::size_t cut = meas.steady_start();
  nlohmann::json measured = meas.results(cut);
  if (!adaptive) reached_error = meas.worst_relative_error(cut);

  nlohmann::json out;
  out["schema"] = "grainflow.run/1";
  out["parameters"] = {{"I", spec.inertial_number},
                       {"K", spec.softness},
                       {"N", spec.n},
                       {"strain", spec.strain},
                       {"seed", spec.seed},
                       {"nc", spec.steps_per_collision},
                       {"skin", spec.skin},
                       {"restitution", spec.restitution},
                       {"friction", spec.friction},
                       {"kt_over_kn", spec.kt_over_kn},
                       {"polydispersity", spec.polydispersity},
                       {"size_sampling", to_string(spec.size_sampling)},
                       {"grain_body", to_string(spec.grain_body)},
                       {"size_law", to_string(spec.size_law)},
                       {"damping", spec.single_damping ? "single" : "per-pair"},
                       {"dashpot", spec.unclipped_dashpot ? "unclipped" : "clipped"},
                       {"tangential_damping", spec.tangential_damping},
                       {"rolling_friction", spec.rolling_friction},
                       {"pressure_response_strain", spec.response_strain},
                       {"pressure_response_time", response_time(spec)},
                       {"samples_per_strain", spec.samples_per_strain},
                       {"P", P},
                       {"d", 1.0},
                       {"rho", params.density},
                       {"shear_rate", gd},
                       {"dt", dt},
                       {"damping_ratio", sim->law().zeta},
                       {"kn", sim->law().kn},
                       {"kt", sim->law().kt}};
  out["provenance"] = {{"version", kVersion},     {"commit", kGitCommit}, {"seed", spec.seed},
                       {"threads", spec.threads}, {"date", utc_now()},    {"compiler", __VERSION__}};
  out["preparation"] = prep_json;
  out["steps"] = shear_steps;
  out["wall_s"] = wall;
  out["particle_steps_per_s"] = static_cast<double>(spec.n) * static_cast<double>(shear_steps) / wall;
  out["list_builds"] = sim->list_builds();
  out["health"] = {
      {"max_overlap_fraction", worst.overlap.fraction},
      {"max_kinetic_stress_over_P", worst.kinetic_stress},
      {"checked_every_steps", kHealthEvery},
      {"limits", {{"max_overlap", limits.max_overlap}, {"max_kinetic_stress", limits.max_kinetic_stress}}}};
  const auto& strain_series = meas.strain_series();
  out["steady_state"] = {
      {"start_strain", cut < strain_series.size() ? nlohmann::json(strain_series[cut])
                       : strain_series.empty()    ? nlohmann::json(nullptr)  // a run shorter than one sample
                                                  : nlohmann::json(strain_series.back())},
      {"start_sample", cut},
      {"samples", strain_series.size() - cut},
      {"criterion", "MSER on sigma_yy/P, phi, F and dv_over_gd (White 1997); the latest of the four"},
      {"drift", meas.drift(cut)}};
  out["run_length"] = {
      {"sheared_strain", gd * dt * static_cast<double>(shear_steps)},
      {"target_error", adaptive ? nlohmann::json(spec.target_error) : nlohmann::json(nullptr)},
      {"target_error_psi", adaptive ? nlohmann::json(psi_target) : nlohmann::json(nullptr)},
      {"min_strain", min_strain},
      {"max_strain", max_strain},
      {"worst_relative_error", std::isfinite(reached_error) ? nlohmann::json(reached_error) : nlohmann::json(nullptr)},
      {"stopped_because", stop_reason}};
  out["measurement_wall_s"] = meas.wall_seconds();
  out["measurement_fraction"] = meas.wall_seconds() / wall;
  for (const char* part :
       {"observables", "beta_definitions", "psi", "pdfs", "velocity_profile", "layers", "homogeneity", "series"})
    out[part] = measured[part];
  return out;
}

std::string result_warning(const nlohmann::json& record) {
  std::string w;
  const nlohmann::json h = record.value("homogeneity", nlohmann::json::object());
  if (h.value("homogeneous", true) == false) {
    w += "not homogeneous:";
    for (const auto& r : h.at("reasons")) {
      w += ' ';
      w += r.get<std::string>();
      w += ';';
    }
  }
  const nlohmann::json d =
      record.value("steady_state", nlohmann::json::object()).value("drift", nlohmann::json::object());
  if (d.value("stationary", true) == false) {
    if (!w.empty()) w += ' ';
    w.append("not stationary: the halves of the steady window differ in");
    for (const auto& [name, c] : d.at("halves").items())
      if (c.value("z", 0.0) >= d.value("threshold_z", kDriftZ)) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " %s (z = %.1f)", name.c_str(), c.value("z", 0.0));
        w += buf;
      }
    w += ";";
  }
  if (!w.empty()) w += " the paper's laws assume steady, homogeneous shear (docs/model.md \"Homogeneity\")";
  return w;
}

nlohmann::json run_replicas(const ShearRunSpec& spec, const Progress& progress) {
  if (spec.replicas < 1 || spec.replicas > 1000)
    throw InputError("--replicas", "must be in [1, 1000] (got " + std::to_string(spec.replicas) + ")");
  if (spec.replicas == 1) return run_shear(spec, progress);
  if (!spec.prepared_in.empty() || !spec.prepared_out.empty())
    throw InputError("--replicas", "replicas each make their own packing: drop --prepared-in/--prepared-out");
  std::vector<nlohmann::json> runs;
  for (int r = 0; r < spec.replicas; ++r) {
    ShearRunSpec one = spec;
    one.seed = spec.seed + static_cast<std::uint64_t>(r);
    if (progress) progress("replica " + std::to_string(r + 1) + " of " + std::to_string(spec.replicas));
    runs.push_back(run_shear(one, progress));
  }
  // the record of the first replica, with observables averaged over replicas: the scatter
  // between independent seeds is the error bar, beside the runs' own errors combined
  nlohmann::json out = runs.front();
  const double R = static_cast<double>(runs.size());
  for (auto& [key, first] : runs.front()["observables"].items()) {
    double sum = 0.0, sum2 = 0.0, block = 0.0;
    int n = 0;
    for (const auto& run : runs) {
      const auto& e = run["observables"][key];
      if (e["value"].is_null()) continue;
      const double v = e["value"].get<double>();
      sum += v;
      sum2 += v * v;
      if (!e["stderr"].is_null()) block += e["stderr"].get<double>() * e["stderr"].get<double>();
      ++n;
    }
    nlohmann::json& o = out["observables"][key];
    if (n < 2) {
      o = {{"value", nullptr}, {"stderr", nullptr}, {"n_eff", n}};
      continue;
    }
    const double mean = sum / n;
    const double var = std::max(0.0, (sum2 - n * mean * mean) / (n - 1));
    // the scatter of R values is known to 1/sqrt(2 (R - 1)): 25% at R = 8
    o = {{"value", mean},
         {"stderr", std::sqrt(var / n)},
         {"n_eff", n},
         {"reliable", n >= 8},
         {"run_stderr_of_mean", std::sqrt(block) / n}};
    (void)first;
  }
  out["replicas"] = nlohmann::json::array();
  for (const auto& run : runs)
    out["replicas"].push_back({{"seed", run["parameters"]["seed"]},
                               {"observables", run["observables"]},
                               {"wall_s", run["wall_s"]},
                               {"steady_state", run["steady_state"]}});
  out["replica_note"] = "observables: mean and standard error over " + std::to_string(runs.size()) +
                        " seeds; pdfs, psi, profile and series are those of the first replica";
  double wall = 0.0;
  for (const auto& run : runs) wall += run["wall_s"].get<double>();
  out["wall_s"] = wall;
  (void)R;
  return out;
}

}  // namespace grainflow
