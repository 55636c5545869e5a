#include "grainflow/sim/shear_run.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <string>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/version.hpp"
#include "grainflow/measure/block_average.hpp"
#include "grainflow/measure/steady_state.hpp"
#include "grainflow/measure/velocity_profile.hpp"
#include "grainflow/sim/preparation.hpp"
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

nlohmann::json estimate_json(const std::vector<double>& series) {
  const BlockEstimate b = block_average(series);
  return {{"value", b.mean}, {"stderr", b.stderr_}, {"n_eff", b.n_effective}};
}

// what a prepared packing depends on: reuse is refused if any differs
nlohmann::json packing_key(const ShearRunSpec& s) {
  return {{"N", s.n},
          {"K", s.softness},
          {"seed", s.seed},
          {"restitution", s.restitution},
          {"friction", s.friction},
          {"kt_over_kn", s.kt_over_kn},
          {"nc", s.steps_per_collision},
          {"skin", s.skin}};
}

}  // namespace

void ShearRunSpec::validate() const {
  require_range("I", inertial_number, 0.0, 10.0, true);
  require_range("K", softness, 0.0, 0.1, true);
  if (n < 2 || n > 10000000) throw InputError("--N", "must be in [2, 1e7] grains (got " + std::to_string(n) + ")");
  require_range("strain", strain, 0.0, 1e7, true, "strain units");
  if (threads < 1 || threads > 1024)
    throw InputError("--threads", "must be in [1, 1024] (got " + std::to_string(threads) + ")");
  require_range("nc", steps_per_collision, 5.0, 1e5, false, "steps per collision");
  require_range("skin", skin, 0.0, 2.0, true, "[d]");
  require_range("e", restitution, kMinRestitution, 1.0, false);
  require_range("mu", friction, 0.0, 10.0, false);
  require_range("kt-ratio", kt_over_kn, 0.0, 1.0, false);
  require_range("pressure-response", response_strain, 0.0, 1e3, true, "strain units");
  require_range("samples-per-strain", samples_per_strain, 0.0, 1e4, true);
  if (profile_bins < 2 || profile_bins > 1000) throw InputError("--profile-bins", "must be in [2, 1000]");
}

static SimParams sim_params(const ShearRunSpec& spec) {
  SimParams params;
  params.contact.softness = spec.softness;
  params.contact.restitution = spec.restitution;
  params.contact.friction = spec.friction;
  params.contact.kt_over_kn = spec.kt_over_kn;
  params.steps_per_collision = spec.steps_per_collision;
  params.skin = spec.skin;
  params.threads = spec.threads;
  return params;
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
    prep_json = {{"source", spec.prepared_in}};
    say("loaded packing " + spec.prepared_in);
  } else {
    if (!spec.prepared_out.empty()) require_writable(spec.prepared_out, "--prepared-out");
    PackingSpec ps;
    ps.n = spec.n;
    ps.seed = spec.seed;
    RandomGas gas = random_gas(ps, params.density);
    sim = std::make_unique<Simulation>(params, std::move(gas.grains), gas.box);
    say("compressing " + std::to_string(spec.n) + " disks to P");
    const CompressionReport rep = compress_to_pressure(*sim);
    prep_json = {{"source", "random sequential addition + isotropic compression"},
                 {"time", rep.time},
                 {"steps", rep.steps},
                 {"solid_fraction", rep.solid_fraction},
                 {"sigma_xx_over_P", rep.sigma_xx_over_P},
                 {"sigma_yy_over_P", rep.sigma_yy_over_P},
                 {"kinetic_energy_per_grain", rep.kinetic_energy_per_grain},
                 {"converged", rep.converged}};
    if (!spec.prepared_out.empty()) {
      write_file_atomically(spec.prepared_out, state_to_json(*sim, packing_key(spec)).dump(), "--prepared-out");
      say("saved packing " + spec.prepared_out);
    }
  }
  prep_json["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prep).count();
  if (sim->particles().size() != spec.n) throw InputError("--prepared-in", "holds a different number of grains");
  start_shear(*sim, spec.inertial_number, spec.response_strain);
  return sim;
}

nlohmann::json run_shear(const ShearRunSpec& spec, const Progress& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const double gd = spec.inertial_number;  // I = gammadot t_i with t_i = d sqrt(rho/P) = 1
  const SimParams params = sim_params(spec);
  nlohmann::json prep_json;
  std::unique_ptr<Simulation> sim = prepare_shear(spec, prep_json, progress);

  // shear: samples at evenly spaced strains; stresses averaged over every step between them
  const double dt = sim->dt();
  const auto steps_per_sample =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(1.0 / (spec.samples_per_strain * gd * dt))));
  const auto n_samples =
      static_cast<std::int64_t>(std::ceil(spec.strain / (gd * dt * static_cast<double>(steps_per_sample))));
  std::vector<double> s_strain, s_syy, s_sxy, s_sxx, s_mu, s_phi, s_z, s_slide;
  VelocityProfile profile(spec.profile_bins);
  double ly_sum = 0.0;
  const double P = params.pressure.target;
  say("shearing at I = " + std::to_string(spec.inertial_number) + " for " + std::to_string(n_samples) + " x " +
      std::to_string(steps_per_sample) + " steps");
  const auto t_shear = std::chrono::steady_clock::now();
  const std::int64_t steps0 = sim->steps();
  const double strain0 = sim->strain();
  for (std::int64_t s = 0; s < n_samples; ++s) {
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (std::int64_t k = 0; k < steps_per_sample; ++k) {
      sim->step();
      const Stress st = sim->stress();
      sxx += st.xx;
      sxy += st.xy;
      syy += st.yy;
    }
    const double inv = 1.0 / static_cast<double>(steps_per_sample);
    s_strain.push_back(sim->strain() - strain0);
    s_sxx.push_back(sxx * inv / P);
    s_sxy.push_back(sxy * inv / P);
    s_syy.push_back(syy * inv / P);
    s_mu.push_back(-sxy / syy);  // shear stress over normal stress, positive for gammadot > 0
    s_phi.push_back(sim->solid_fraction());
    s_z.push_back(sim->coordination());
    s_slide.push_back(sim->forces().contacts > 0 ? sim->forces().sliding / sim->forces().contacts : 0.0);
    profile.accumulate(sim->particles(), sim->box().ly());
    ly_sum += sim->box().ly();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_shear).count();
  const std::int64_t shear_steps = sim->steps() - steps0;

  // the steady state starts where MSER truncates the normal stress and solid fraction series
  const std::size_t cut = std::max(mser_truncation(s_syy), mser_truncation(s_phi));
  auto steady = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(cut), v.end());
  };
  const double ly_mean = ly_sum / static_cast<double>(n_samples);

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
                       {"pressure_response_strain", spec.response_strain},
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
  out["steady_state"] = {{"start_strain", cut < s_strain.size() ? s_strain[cut] : 0.0},
                         {"samples", s_strain.size() - cut},
                         {"criterion", "MSER on sigma_yy/P and phi (White 1997)"}};
  out["observables"] = {{"mu_eff", estimate_json(steady(s_mu))},
                        {"phi", estimate_json(steady(s_phi))},
                        {"Z", estimate_json(steady(s_z))},
                        {"sigma_yy_over_P", estimate_json(steady(s_syy))},
                        {"sigma_xx_over_P", estimate_json(steady(s_sxx))},
                        {"sliding_fraction", estimate_json(steady(s_slide))}};
  out["velocity_profile"] = {{"y", profile.centres(ly_mean)},
                             {"vx", profile.mean_vx()},
                             {"slope_over_gd", profile.slope(ly_mean) / gd},
                             {"max_deviation_over_gd_ly", profile.max_deviation(ly_mean) / (gd * ly_mean)}};
  out["series"] = {{"strain", s_strain}, {"sigma_yy_over_P", s_syy}, {"phi", s_phi}, {"mu_eff", s_mu}};
  return out;
}

}  // namespace grainflow
