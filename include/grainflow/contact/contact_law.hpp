#pragma once
// Parameters of the linear spring-dashpot contact with a Coulomb-capped tangential spring,
// derived from the physical inputs (K, e, mu, k_t/k_n). Every pair gets the damping ratio
// zeta, i.e. gamma_n = 2 zeta sqrt(m_eff k_n), so every pair rebounds with the same e
// whatever its masses.
namespace grainflow {

struct ContactSpec {
  double softness = 1e-3;    // K = P d / k_n
  double restitution = 0.5;  // e, normal coefficient of restitution of a binary collision
  double friction = 0.5;     // mu, Coulomb coefficient
  double kt_over_kn = 0.5;   // tangential to normal stiffness ratio
  double pressure = 1.0;     // P, sets k_n = P d / K
  double diameter = 1.0;     // d, mean diameter
  // a variant (issue 21): > 0 gives every pair the damping coefficient of a pair of this reduced
  // mass, so only such pairs rebound with e; 0 (the model): each pair its own, all rebound with e
  double single_damping_mass = 0.0;
  // a variant (issue 21): false leaves the dashpot unclipped (attractive at the end of a
  // collision, as LAMMPS's damping tsuji without limit_damping), with zeta for that law
  bool clipped = true;
  // a variant (issue 21): > 0 adds a tangential dashpot gamma_t = this fraction of the pair's
  // gamma_n (LAMMPS's xgammat); 0 (the model): no tangential damping
  double tangential_damping = 0.0;
  // a variant (issue 21): > 0 adds rolling resistance, a rolling spring of stiffness k_t capped
  // at this coefficient times f_n (docs/model.md section 4); 0 (the model): none
  double rolling_friction = 0.0;
};

struct ContactLaw {
  double kn = 0.0;                   // normal stiffness [P]
  double kt = 0.0;                   // tangential stiffness [P]
  double mu = 0.0;                   // Coulomb coefficient
  double zeta = 0.0;                 // damping ratio of the normal dashpot
  double single_damping_mass = 0.0;  // see ContactSpec
  bool clipped = true;               // see ContactSpec
  double tangential_damping = 0.0;   // gamma_t / gamma_n, see ContactSpec
  double mu_roll = 0.0;              // rolling friction coefficient, see ContactSpec
  double kr = 0.0;                   // rolling stiffness [P], k_t

  // the damping ratio of a pair of reduced mass m_eff: zeta, or with one coefficient for all
  // pairs zeta sqrt(single_damping_mass / m_eff) (lighter pairs are more damped)
  double pair_damping_ratio(double m_eff) const;

  // gamma_n = 2 zeta sqrt(m_eff k_n) for a pair of reduced mass m_eff [rho d^2]
  double damping(double m_eff) const;
  // duration of a binary collision of reduced mass m_eff under the force-clipped law [t_i]
  // (throws InputError if that pair would be overdamped, possible only with one coefficient)
  double contact_duration(double m_eff) const;
};

ContactLaw make_contact_law(const ContactSpec& spec);

// The force-clipped dashpot, f_n = max(0, k_n delta + gamma_n d(delta)/dt). With zeta < 1 the
// overlap follows delta = (v0/w) exp(-zeta w0 t) sin(w t), w = w0 sqrt(1-zeta^2), until the force
// first vanishes at w t* = pi - atan2(2 zeta sqrt(1-zeta^2), 1 - 2 zeta^2); the grains then
// separate freely (Schwager & Poeschel 2007, Granular Matter 9, 465). Restitution is
// e = -delta'(t*)/v0 and the contact lasts t*.
double clipped_restitution(double zeta);
double clipped_duration_times_w0(double zeta);
// The unclipped law: the contact ends when the overlap closes, at w t = pi, so
// e = exp(-zeta pi / sqrt(1 - zeta^2)) and zeta = -ln e / sqrt(pi^2 + ln^2 e).
double unclipped_damping_ratio_for_restitution(double e);
double unclipped_restitution(double zeta);
// inverse of clipped_restitution on [kMinRestitution, 1]
double damping_ratio_for_restitution(double e);
inline constexpr double kMinRestitution = 0.14;  // e at zeta -> 1 is exp(-2) = 0.135
// fewest time steps per binary collision a run accepts (the stability margin: docs/robustness.md)
inline constexpr double kMinStepsPerCollision = 5.0;

}  // namespace grainflow
