#include "grainflow/state/particles.hpp"

#include <numbers>

namespace grainflow {

void Particles::resize(std::size_t n) {
  for (auto* column : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &inv_mass, &inv_inertia})
    column->resize(n, 0.0);
  const std::size_t old = id.size();
  id.resize(n);
  for (std::size_t i = old; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp(order.size());
  for (auto* column : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &inv_mass, &inv_inertia}) {
    for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = (*column)[order[k]];
    column->swap(tmp);
  }
  std::vector<std::uint32_t> ids(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) ids[k] = id[order[k]];
  id.swap(ids);
}

void Particles::set_grain(std::size_t i, double r, double rho, GrainBody body) {
  const double m = grain_mass(body, r, rho);
  radius[i] = r;
  inv_mass[i] = 1.0 / m;
  inv_inertia[i] = 1.0 / (inertia_over_m_r2(body) * m * r * r);
}

}  // namespace grainflow
