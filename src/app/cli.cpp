// The state-point flags that `run` and `bench` share.
#include "cli.hpp"

#include <cstdio>

#include "grainflow/core/input_error.hpp"

namespace grainflow::cli {

void add_state_point_flags(CLI::App& cmd, RunFlags& f) {
  ShearRunSpec& s = f.spec;
  cmd.add_option("--I", s.inertial_number, "inertial number I = gammadot d sqrt(rho/P), in (0, 1] (the dense regime)")
      ->capture_default_str();
  cmd.add_option("--K", s.softness, "softness K = P d / k_n, in (0, 0.01], with I sqrt(K) <= 0.05 (rigid grains)")
      ->capture_default_str();
  cmd.add_option("--N", f.n, "number of disks, in [2, 1e7]")->capture_default_str();
  cmd.add_option("--seed", s.seed, "random seed of the packing, >= 0")->capture_default_str();
  cmd.add_option("--threads", s.threads, "OpenMP threads for this run, in [1, 1024]")->capture_default_str();
  cmd.add_option("--nc", s.steps_per_collision,
                 "time steps per collision of the two smallest grains (dt = t_c/nc), in [5, 1e5]")
      ->capture_default_str();
  cmd.add_option("--skin", f.skin,
                 "Verlet skin [d], in (0, 2]; by default chosen by I, K and n_c to balance list builds against "
                 "listed pairs: 0.2 up to I ~ 0.1 at K = 1e-3, n_c = 20, and up to 0.5 (docs/performance.md "
                 "\"The skin\"); the list is exact at any skin");
  cmd.add_option("--e", s.restitution, "normal restitution coefficient, in [0.14, 1]")->capture_default_str();
  cmd.add_option("--mu", s.friction, "Coulomb friction coefficient, in [0, 10]")->capture_default_str();
  cmd.add_option("--kt-ratio", s.kt_over_kn, "tangential/normal stiffness k_t/k_n, in [0, 1]")->capture_default_str();
  cmd.add_option("--tangential-damping", s.tangential_damping,
                 "gamma_t / gamma_n, in [0, 1]: 0 (the model) has no tangential dashpot; a variant adds f_t = "
                 "-gamma_t v_t to the spring, inside the Coulomb cap")
      ->capture_default_str();
  cmd.add_option("--rolling-friction", s.rolling_friction,
                 "mu_r, in [0, 1]: 0 (the model) has no rolling resistance; a variant adds a rolling spring of "
                 "stiffness k_t on R* (omega_i - omega_j), its torque capped at mu_r R* f_n")
      ->capture_default_str();
  cmd.add_option("--polydispersity", s.polydispersity,
                 "diameters uniform in d (1 - w, 1 + w); w in [0, 0.9], size ratio (1+w)/(1-w)")
      ->capture_default_str();
  cmd.add_option("--grain-body", f.grain_body,
                 "disk (the model: m = rho pi d^2/4, I = m d^2/8) or sphere (a variant: m = rho pi d^3/6, "
                 "I = m d^2/10), the mass and moment of inertia of a grain of diameter d")
      ->capture_default_str();
  cmd.add_option("--dashpot", f.dashpot,
                 "clipped (the model: f_n = max(0, k_n delta + gamma_n v_n), never attractive) or unclipped (a "
                 "variant: attractive at the end of a collision, zeta for that law)")
      ->capture_default_str();
  cmd.add_option("--damping", f.damping,
                 "per-pair (the model: gamma_n = 2 zeta sqrt(m_eff k_n), every pair rebounds with e) or single (a "
                 "variant: every pair the gamma_n of two mean grains; lighter pairs rebound with less than e)")
      ->capture_default_str();
  cmd.add_option("--size-law", f.size_law,
                 "diameter (the model: diameters uniform on (1 - w, 1 + w) d) or area (a variant: d^2 uniform on "
                 "the same range, so the mean diameter is (1 + w^2/3) d)")
      ->capture_default_str();
  cmd.add_option("--size-sampling", f.size_sampling,
                 "how the N diameters sample the uniform law: quantiles (the same sizes for every seed) or "
                 "independent (i.i.d. draws)")
      ->capture_default_str();
  cmd.add_option("--max-overlap", s.max_overlap,
                 "blow-up limit: an overlap above this fraction of the smaller diameter stops the run, in (0, 1]")
      ->capture_default_str();
  cmd.add_option("--pressure-response", s.response_strain,
                 "response time of the height control [strain units], in (0, 1000]")
      ->capture_default_str();
  cmd.add_option("--pressure-response-max-time", s.response_time_max,
                 "cap on the height control's response time [t_i], in (0, 1e6]; 0: none (at low I a strain "
                 "unit is a long time: docs/model.md section 6)")
      ->capture_default_str();
  cmd.add_option("--preparation", f.preparation,
                 "how the packing is brought to rest at P: compression (molecular dynamics; 32 and 92 t_i at 10^4 "
                 "and 10^5 grains) or fire (FIRE's quench at n_c = 20; 17, 22 and 32 t_i at 10^4, 10^5 and 10^6: "
                 "docs/performance.md \"Large cells\")")
      ->capture_default_str();
  cmd.add_option("--tiles", s.tiles,
                 "> 1: prepare N / tiles^2 grains and repeat that packing tiles x tiles times, a preparation of the "
                 "tile's cost at any N; the copies come apart within a strain unit of shear and the steady window "
                 "starts after (docs/model.md section 11, \"Tiling\")")
      ->capture_default_str();
  cmd.add_option(
      "--prepared-in", s.prepared_in,
      "reuse a packing saved by --prepared-out (same N, K, seed, contact law and skin: name --skin where the "
      "state point's default would differ)");
  cmd.add_option("--prepared-out", s.prepared_out, "save the packing at rest at P (JSON) for reuse");
  cmd.add_flag("--quiet", f.quiet, "no progress messages on stderr");
}

void finish_spec(RunFlags& f) {
  if (f.n < 2 || f.n > 10000000)
    throw InputError("--N", "must be in [2, 1e7] grains (got " + std::to_string(f.n) + ")");
  f.spec.n = static_cast<std::size_t>(f.n);
  f.spec.size_sampling = size_sampling_from_string(f.size_sampling, "--size-sampling");
  f.spec.grain_body = grain_body_from_string(f.grain_body, "--grain-body");
  f.spec.size_law = size_law_from_string(f.size_law, "--size-law");
  f.spec.preparation = preparation_method_from_string(f.preparation, "--preparation");
  // a two-way choice: whether `value` is the variant, refusing anything but the two names
  auto is_variant = [](const char* flag, const std::string& value, const char* model, const char* variant) {
    if (value != model && value != variant)
      throw InputError(flag, std::string("must be ") + model + " or " + variant + " (got \"" + value + "\")");
    return value == variant;
  };
  f.spec.single_damping = is_variant("--damping", f.damping, "per-pair", "single");
  f.spec.unclipped_dashpot = is_variant("--dashpot", f.dashpot, "clipped", "unclipped");
  f.spec.skin = f.skin;
  validate_choosing_skin(f.spec);
}

Progress progress_for(const RunFlags& f) {
  if (f.quiet) return {};
  return [](const std::string& s) { std::fprintf(stderr, "grainflow: %s\n", s.c_str()); };
}

}  // namespace grainflow::cli
