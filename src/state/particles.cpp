#include "grainflow/state/particles.hpp"

#include <numbers>

namespace grainflow {

void Particles::resize(std::size_t n) {
  for (auto* column : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &inv_mass, &inv_inertia})
    column->resize(n, 0.0);
}

void Particles::set_disk(std::size_t i, double r, double rho) {
  const double m = rho * std::numbers::pi * r * r;  // areal mass of a disk
  radius[i] = r;
  inv_mass[i] = 1.0 / m;
  inv_inertia[i] = 2.0 / (m * r * r);  // uniform disk: I = m r^2 / 2
}

}  // namespace grainflow
