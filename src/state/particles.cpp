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

void Particles::permute(const std::vector<std::uint32_t>& order, int threads) {
  const auto n = static_cast<long long>(order.size());
  std::vector<double> tmp(order.size());
  for (auto* column : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &inv_mass, &inv_inertia}) {
    const std::vector<double>& from = *column;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long long k = 0; k < n; ++k) tmp[k] = from[order[k]];
    column->swap(tmp);
  }
  std::vector<std::uint32_t> ids(order.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long k = 0; k < n; ++k) ids[k] = id[order[k]];
  id.swap(ids);
}

void Particles::set_grain(std::size_t i, double r, double rho, GrainBody body) {
  const double m = grain_mass(body, r, rho);
  radius[i] = r;
  inv_mass[i] = 1.0 / m;
  inv_inertia[i] = 1.0 / (inertia_over_m_r2(body) * m * r * r);
}

}  // namespace grainflow
