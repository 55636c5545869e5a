#pragma once
// Particle fields as named columns (struct of arrays). Kernels take the columns they use.
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace grainflow {

// Whose mass and moment of inertia a grain of radius r has (docs/model.md section 2):
// - Disk (the model): areal density rho, m = rho pi r^2, I = m r^2 / 2;
// - Sphere (a variant, issue 21): m = rho (4/3) pi r^3 (the paper's force scale P d^2 reads as
//   three-dimensional units), I = (2/5) m r^2, still moving in the plane.
enum class GrainBody { Disk, Sphere };
inline double grain_mass(GrainBody b, double r, double rho) {
  return b == GrainBody::Disk ? rho * std::numbers::pi * r * r : rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}
inline double inertia_over_m_r2(GrainBody b) { return b == GrainBody::Disk ? 0.5 : 0.4; }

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
  // reorder every column: new slot k holds the grain that was in slot order[k] (the slots
  // shared among `threads`)
  void permute(const std::vector<std::uint32_t>& order, int threads = 1);

  // radius r, and the mass and moment of inertia of `body` of density rho
  void set_grain(std::size_t i, double r, double rho, GrainBody body);
  void set_disk(std::size_t i, double r, double rho) { set_grain(i, r, rho, GrainBody::Disk); }
  double mass(std::size_t i) const { return 1.0 / inv_mass[i]; }
};

}  // namespace grainflow
