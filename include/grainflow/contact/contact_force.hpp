#pragma once
// The contact force as a composition of small parts, each testable alone:
// pair kinematics -> normal spring-dashpot (clipped) -> tangential spring with Coulomb cap.
// Conventions: n points from i to j, t = z x n = (-n_y, n_x); forces are those on i.
#include <algorithm>
#include <cmath>

#include "grainflow/contact/contact_law.hpp"
#include "grainflow/core/select.hpp"

namespace grainflow {

struct PairKinematics {
  double nx, ny;    // unit normal from i to j
  double delta;     // overlap r_i + r_j - |r_ij| [d], > 0 in contact
  double vn;        // rate of overlap d(delta)/dt = (v_i - v_j) . n [d/t_i]
  double vt;        // sliding velocity of i's contact point relative to j's, along t [d/t_i]
  double inv_dist;  // 1 / |r_ij| [1/d]
};

// (dx, dy) = r_j - r_i (the image of j); (dvx, dvy) = v_i - v_j(image). Call only in contact.
inline PairKinematics pair_kinematics(double dx, double dy, double dist, double ri, double rj, double dvx, double dvy,
                                      double omega_i, double omega_j) {
  PairKinematics k;
  const double inv = 1.0 / dist;
  k.inv_dist = inv;
  k.nx = dx * inv;
  k.ny = dy * inv;
  k.delta = ri + rj - dist;
  k.vn = dvx * k.nx + dvy * k.ny;
  // contact points move at v_i + omega_i r_i t and v_j - omega_j r_j t
  k.vt = -dvx * k.ny + dvy * k.nx + omega_i * ri + omega_j * rj;
  return k;
}

// f_n = max(0, k_n delta + gamma_n d(delta)/dt): never attractive. Unclipped (a variant,
// issue 21), the dashpot pulls at the end of a collision: f_n = k_n delta + gamma_n d(delta)/dt.
template <bool Clipped = true>
inline double normal_force(double kn, double gamma_n, double delta, double vn) {
  if constexpr (Clipped)
    return std::max(0.0, kn * delta + gamma_n * vn);
  else
    return kn * delta + gamma_n * vn;
}

struct TangentialForce {
  double ft;     // force on i along t [P d]
  bool sliding;  // the Coulomb cap was reached this step
};

// Incremental spring xi += v_t dt, f_t = -k_t xi, capped at mu f_n; on slip the spring is
// reset to the length that carries exactly mu f_n (Cundall & Strack 1979). Damped (a variant,
// issue 21): f_t = -k_t xi - gamma_t v_t, and on slip the spring carries mu f_n with the
// dashpot's part (as LAMMPS's linear_history).
template <bool Damped = false>
inline TangentialForce tangential_force(double kt, double mu, double fn, double vt, double dt, double& xi,
                                        double gamma_t = 0.0) {
  xi += vt * dt;
  double trial = -kt * xi;
  if constexpr (Damped) trial -= gamma_t * vt;
  const double cap = mu * fn;
  // selects, not branches: a pair loop meets slip at random (core/select.hpp)
  const bool sliding = !(std::abs(trial) <= cap);
  const double capped = std::copysign(cap, trial);
  double carried = capped;  // the spring's part of the capped force
  if constexpr (Damped) carried += gamma_t * vt;
  const double xi_slip = select(kt > 0.0, -carried * (1.0 / kt), 0.0);  // 1/k_t: hoisted out of a pair loop
  xi = select(sliding, xi_slip, xi);
  return {select(sliding, capped, trial), sliding};
}

// Rolling resistance (a variant, issue 21): a spring on the relative rolling displacement,
// xi_r += R* (omega_i - omega_j) dt with R* = r_i r_j / (r_i + r_j), f_r = -k_r xi_r capped at
// mu_r f_n and reset to the cap on rolling (Iwashita & Oda 1998, J. Eng. Mech. 124, 285; the
// spring-slider of Ai et al. 2011, Powder Technol. 206, 269, without its dashpot). The torques
// are R* f_r on i and -R* f_r on j: no force, and no net torque on the pair.
inline double rolling_force(double kr, double mu_r, double fn, double v_roll, double dt, double& xi_r) {
  xi_r += v_roll * dt;
  const double trial = -kr * xi_r;
  const double cap = mu_r * fn;
  const bool rolling = !(std::abs(trial) <= cap);
  const double capped = std::copysign(cap, trial);
  xi_r = select(rolling, select(kr > 0.0, -capped * (1.0 / kr), 0.0), xi_r);
  return select(rolling, capped, trial);
}

struct ContactForce {
  double fn, ft;  // normal (repulsive, >= 0) and tangential force magnitudes on i [P d]
  bool sliding;
};

// The two forms of the contact force, each without a test so that a loop over contacts
// vectorises; contact_force picks one by mu.
template <bool Clipped = true>
inline ContactForce frictionless_contact_force(const ContactLaw& law, double gamma_n, const PairKinematics& k,
                                               double& xi) {
  xi = 0.0;  // frictionless: no spring to keep
  return {normal_force<Clipped>(law.kn, gamma_n, k.delta, k.vn), 0.0, false};
}

template <bool Clipped = true, bool TangentiallyDamped = false>
inline ContactForce frictional_contact_force(const ContactLaw& law, double gamma_n, const PairKinematics& k, double dt,
                                             double& xi) {
  const double fn = normal_force<Clipped>(law.kn, gamma_n, k.delta, k.vn);
  // the Coulomb cap is mu |f_n|: an attractive unclipped f_n caps by its magnitude
  double cap_fn = fn;
  if constexpr (!Clipped) cap_fn = std::abs(fn);
  const TangentialForce t =
      tangential_force<TangentiallyDamped>(law.kt, law.mu, cap_fn, k.vt, dt, xi, law.tangential_damping * gamma_n);
  return {fn, t.ft, t.sliding};
}

// The form of the law for a pair: frictionless or not, clipped or not, tangentially damped or not.
inline ContactForce contact_force(const ContactLaw& law, double gamma_n, const PairKinematics& k, double dt,
                                  double& xi) {
  if (law.mu == 0.0)
    return law.clipped ? frictionless_contact_force<true>(law, gamma_n, k, xi)
                       : frictionless_contact_force<false>(law, gamma_n, k, xi);
  const bool damped = law.tangential_damping > 0.0;
  if (law.clipped)
    return damped ? frictional_contact_force<true, true>(law, gamma_n, k, dt, xi)
                  : frictional_contact_force<true, false>(law, gamma_n, k, dt, xi);
  return damped ? frictional_contact_force<false, true>(law, gamma_n, k, dt, xi)
                : frictional_contact_force<false, false>(law, gamma_n, k, dt, xi);
}

}  // namespace grainflow
