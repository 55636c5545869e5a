#pragma once
// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gaehler, Moseler & Gumbsch,
// PRL 97, 170201, 2006), as a velocity modifier applied after each velocity-Verlet step of
// the preparation. With the power P = sum_i (F_i . v_i + T_i omega_i) of the forces at t + dt:
//   P > 0:  v <- (1 - alpha) v + alpha |v| F / |F|  (the grains' translational velocities and
//           forces as one 2N-vector), and after more than n_min such steps in a row
//           alpha <- f_alpha alpha;
//   P <= 0: v = omega = 0 and alpha <- alpha_start (the state went uphill: stop, start again).
// The uphill stop is what relaxes a large cell fast: it takes the energy out of every mode at
// once, the long-wavelength ones that the contacts' dashpots hardly damp included (a dashpot
// acts on relative velocities, so a mode of wavelength lambda is damped as (d / lambda)^2).
// FIRE's time-step growth (f_inc, dt_max) is left out: the step stays the contact law's
// resolved one, and the preparation is made cheaper by a coarser n_c instead (docs/model.md
// section 11). The sums are chunked in a fixed order: bitwise the same on any thread count.
#include <array>
#include <cstdint>
#include <vector>

#include "grainflow/state/particles.hpp"

namespace grainflow {

struct FireSettings {  // Bitzek et al.'s values
  double alpha_start = 0.1;
  double f_alpha = 0.99;
  int n_min = 5;
};

class FireQuench {
 public:
  explicit FireQuench(FireSettings settings = {});
  // one FIRE update of p's velocities from its forces (those of the step just made), on
  // `threads` threads; returns true if the velocities were set to zero (P <= 0)
  bool update(Particles& p, int threads);
  std::int64_t resets() const { return resets_; }
  double alpha() const { return alpha_; }

 private:
  FireSettings settings_;
  double alpha_;
  int downhill_steps_ = 0;  // steps with P > 0 in a row
  std::int64_t resets_ = 0;
  std::vector<std::array<double, 3>> partials_;  // scratch for the chunked sums
};

}  // namespace grainflow
