#include "grainflow/contact/contact_law.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "grainflow/core/input_error.hpp"

namespace grainflow {

namespace {
// phase w t* at which the clipped force first vanishes (see header)
double clip_phase(double zeta) {
  const double w = std::sqrt(1.0 - zeta * zeta);
  return std::numbers::pi - std::atan2(2.0 * zeta * w, 1.0 - 2.0 * zeta * zeta);
}
}  // namespace

double clipped_duration_times_w0(double zeta) { return clip_phase(zeta) / std::sqrt(1.0 - zeta * zeta); }

double clipped_restitution(double zeta) {
  const double w = std::sqrt(1.0 - zeta * zeta);
  const double phase = clip_phase(zeta);
  // delta'(t*)/v0 = exp(-zeta w0 t*) (cos(w t*) - zeta sin(w t*)/w), with w0 = 1
  return std::exp(-zeta * phase / w) * (zeta * std::sin(phase) / w - std::cos(phase));
}

double damping_ratio_for_restitution(double e) {
  if (!(e >= kMinRestitution && e <= 1.0))
    throw InputError("restitution",
                     "must be in [" + std::to_string(kMinRestitution) + ", 1] (got " + std::to_string(e) + ")");
  if (e == 1.0) return 0.0;
  double lo = 0.0, hi = 0.999999;  // clipped_restitution decreases monotonically in zeta
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (clipped_restitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double unclipped_restitution(double zeta) { return std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta)); }

double unclipped_damping_ratio_for_restitution(double e) {
  (void)damping_ratio_for_restitution(e);  // the same range check
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double ContactLaw::pair_damping_ratio(double m_eff) const {
  return single_damping_mass > 0.0 ? zeta * std::sqrt(single_damping_mass / m_eff) : zeta;
}

double ContactLaw::damping(double m_eff) const {
  // gamma_n = 2 zeta sqrt(m k_n) with the pair's own m, or one m for every pair (the variant)
  return 2.0 * zeta * std::sqrt((single_damping_mass > 0.0 ? single_damping_mass : m_eff) * kn);
}

double ContactLaw::contact_duration(double m_eff) const {
  if (single_damping_mass > 0.0) {
    const double z = pair_damping_ratio(m_eff);
    if (!(z < 1.0))
      throw InputError("--damping", "one damping coefficient for all pairs overdamps a pair of reduced mass " +
                                        std::to_string(m_eff) + " (damping ratio " + std::to_string(z) +
                                        " >= 1): lower the polydispersity or use per-pair damping");
    return (clipped ? clipped_duration_times_w0(z) : std::numbers::pi / std::sqrt(1.0 - z * z)) * std::sqrt(m_eff / kn);
  }
  if (!clipped) return std::numbers::pi / std::sqrt(1.0 - zeta * zeta) * std::sqrt(m_eff / kn);
  return clipped_duration_times_w0(zeta) * std::sqrt(m_eff / kn);
}

ContactLaw make_contact_law(const ContactSpec& spec) {
  if (!(spec.softness > 0.0 && spec.softness <= 0.1))
    throw InputError("K", "must be in (0, 0.1] (got " + std::to_string(spec.softness) + ")");
  if (!(spec.friction >= 0.0 && spec.friction <= 10.0))
    throw InputError("mu", "must be in [0, 10] (got " + std::to_string(spec.friction) + ")");
  if (!(spec.kt_over_kn >= 0.0 && spec.kt_over_kn <= 1.0))
    throw InputError("kt-ratio", "must be in [0, 1] (got " + std::to_string(spec.kt_over_kn) + ")");
  ContactLaw law;
  law.kn = spec.pressure * spec.diameter / spec.softness;  // K = P d / k_n
  law.kt = spec.kt_over_kn * law.kn;
  law.mu = spec.friction;
  law.clipped = spec.clipped;
  law.zeta = spec.clipped ? damping_ratio_for_restitution(spec.restitution)
                          : unclipped_damping_ratio_for_restitution(spec.restitution);
  if (!(spec.single_damping_mass >= 0.0))
    throw InputError("damping", "the single damping mass must be >= 0 (0: per-pair damping)");
  law.single_damping_mass = spec.single_damping_mass;
  if (!(spec.tangential_damping >= 0.0 && spec.tangential_damping <= 1.0))
    throw InputError("tangential-damping",
                     "must be in [0, 1] (gamma_t / gamma_n; got " + std::to_string(spec.tangential_damping) + ")");
  law.tangential_damping = spec.tangential_damping;
  if (!(spec.rolling_friction >= 0.0 && spec.rolling_friction <= 1.0))
    throw InputError("rolling-friction", "must be in [0, 1] (got " + std::to_string(spec.rolling_friction) + ")");
  if (spec.rolling_friction > 0.0 && !(spec.friction > 0.0 && spec.kt_over_kn > 0.0))
    throw InputError("rolling-friction", "needs friction, mu > 0 and k_t > 0 (its spring has the stiffness k_t)");
  law.mu_roll = spec.rolling_friction;
  law.kr = law.kt;
  return law;
}

}  // namespace grainflow
