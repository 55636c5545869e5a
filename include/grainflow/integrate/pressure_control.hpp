#pragma once
// First-order (kinematic) control of one cell length L: d ln L/dt = (sigma - P)/(P tau),
// applied as an affine rescaling of the coordinates along that axis. At steady state the
// time average of sigma is exactly P, since ln L stays bounded. The law is integrated by
// backward Euler, linearised with the affine stiffness S = -d sigma/d ln L (the contacts'
// response to the rescaling): the increment is dt (sigma - P)/(P tau + S dt). That keeps the
// update stable for stiff grains (S ~ k_n) with no bound on dt/tau, and equals the
// explicit law when S dt << P tau.
#include <algorithm>

namespace grainflow {

struct PressureControl {
  double target = 1.0;         // P [force/length]
  double response_time = 1.0;  // tau [t_i]
  double max_excess = 10.0;    // |sigma/P - 1| is clamped to this during violent transients

  // ln(L_new / L_old) for one step dt, from the current sigma and affine stiffness S >= 0
  double log_increment(double sigma, double stiffness, double dt) const {
    const double excess = std::clamp((sigma - target) / target, -max_excess, max_excess);
    return dt * excess * target / denominator(stiffness, dt);
  }
  // P tau + S dt: the increment is dt (sigma - P) over it, so the control holds the mean of
  // sigma - P weighted by its inverse at zero, not the plain mean (docs/model.md section 6)
  double denominator(double stiffness, double dt) const {
    return target * response_time + std::max(0.0, stiffness) * dt;
  }
};

}  // namespace grainflow
