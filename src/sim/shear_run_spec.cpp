#include "grainflow/sim/shear_run_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "grainflow/core/input_error.hpp"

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

// the tiling must cut N into tiles^2 equal tiles, each wide enough for the list's reach
void validate_tiles(const ShearRunSpec& s) {
  if (s.tiles < 1 || s.tiles > 1000)
    throw InputError("--tiles", "must be in [1, 1000] (got " + std::to_string(s.tiles) + ")");
  const auto k2 = static_cast<std::size_t>(s.tiles) * static_cast<std::size_t>(s.tiles);
  ShearRunSpec tile;  // the tile's own cell: its N, with the run's sizes, aspect and skin
  tile.n = s.n / k2;
  tile.polydispersity = s.polydispersity;
  tile.size_law = s.size_law;
  tile.aspect = s.aspect;
  tile.skin = s.skin;
  const std::size_t least = smallest_grain_count(tile);
  if (s.n % k2 != 0 || tile.n < least) {
    std::string allowed;
    for (std::size_t k = 1; k * k * least <= s.n && allowed.size() < 200; ++k)
      if (s.n % (k * k) == 0) allowed += (allowed.empty() ? "" : ", ") + std::to_string(k);
    throw InputError("--tiles", "must cut N = " + std::to_string(s.n) + " into tiles^2 equal tiles of at least " +
                                    std::to_string(least) + " grains (the list's reach): " + allowed + " (got " +
                                    std::to_string(s.tiles) + ")");
  }
}

}  // namespace

nlohmann::json packing_key(const ShearRunSpec& s) {
  const nlohmann::json all = run_parameters(s);
  nlohmann::json key;
  for (const char* k :
       {"N", "K", "seed", "polydispersity", "size_sampling", "restitution", "friction", "kt_over_kn", "nc", "skin"})
    key[k] = all.at(k);
  for (const char* k : {"aspect", "grain_body", "size_law", "damping", "dashpot", "tangential_damping",
                        "rolling_friction", "preparation", "tiles"})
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
  params.min_grains_per_measurement_thread = spec.min_grains_per_measurement_thread;
  params.mean_flow_follows_height = !spec.positions_only_rescale;
  return params;
}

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
  if (tiles != 1) validate_tiles(*this);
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

double skin_for(const ShearRunSpec& s) {
  // the grains' fluctuation speed [d/t_i], dv_over_gd x I of the paper grid's records
  // (results/paper.json: 0.0076, 0.033, 0.13 and 0.52 at I = 0.001, 0.01, 0.1 and 0.9)
  const double v = 0.55 * std::pow(s.inertial_number, 0.62);
  const double dt = smallest_pair_collision_time(s) / s.steps_per_collision;
  // 13.0: the optimum measured at (0.9, 1e-3), n_c = 20 (0.4-0.5, docs/performance.md "The skin"),
  // with (0.1, 1e-3) kept at 0.2 (0.22 before rounding)
  const double best = 13.0 * std::sqrt(v * dt);
  // to 0.05 d, never below the 0.2 d of every earlier record (below it the gain was within the
  // machine's noise) nor above 0.5 d (where the extra pairs were measured to cost more)
  ShearRunSpec chosen = s;
  // (n / 20, not 0.05 n: that gives 0.30000000000000004 for n = 6, and the skin is in the key)
  chosen.skin = std::clamp(std::round(best / 0.05) / 20.0, 0.2, 0.5);
  // a cell (or a tiled packing's tile) too small for the wider skin's reach keeps 0.2 (the
  // smallest cells of the tests)
  return smallest_grain_count(chosen) <= s.preparation_grains() ? chosen.skin : ShearRunSpec{}.skin;
}

void validate_choosing_skin(ShearRunSpec& s) {
  const bool choose = std::isnan(s.skin);
  if (choose) s.skin = ShearRunSpec{}.skin;
  s.validate();
  if (choose) s.skin = skin_for(s);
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
  // issue 32's preparation, likewise: a record without the key was prepared by compression
  if (s.preparation != PreparationMethod::Compression) j["preparation"] = to_string(s.preparation);
  if (s.tiles != 1) j["tiles"] = s.tiles;
  return j;
}

HealthLimits health_limits(const ShearRunSpec& s) {
  HealthLimits h;
  h.max_overlap = s.max_overlap;
  return h;
}

}  // namespace grainflow
