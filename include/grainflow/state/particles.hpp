#pragma once
// Particle fields as named columns (struct of arrays). Kernels take the columns they use.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace grainflow {

struct Particles {
  // position [d], inside the cell: 0 <= x < Lx, 0 <= y < Ly
  std::vector<double> x, y;
  // laboratory-frame velocity [d/t_i] and angular velocity [1/t_i]
  std::vector<double> vx, vy, omega;
  // net force [P d] and torque [P d^2] from the last force evaluation
  std::vector<double> fx, fy, torque;
  // radius [d], 1/mass [1/(rho d^2)], 1/moment of inertia
  std::vector<double> radius, inv_mass, inv_inertia;
  // the grain's identity: storage order changes when grains are sorted in space
  std::vector<std::uint32_t> id;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // reorder every column: new slot k holds the grain that was in slot order[k]
  void permute(const std::vector<std::uint32_t>& order);

  // Disks of areal density rho: m = rho pi r^2, I = m r^2 / 2.
  void set_disk(std::size_t i, double r, double rho);
  double mass(std::size_t i) const { return 1.0 / inv_mass[i]; }
};

}  // namespace grainflow
