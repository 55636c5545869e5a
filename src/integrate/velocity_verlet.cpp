#include "grainflow/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <cmath>

namespace grainflow {

void kick(Particles& p, double h, int threads) {
  const long long n = static_cast<long long>(p.size());
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict om = p.omega.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict tq = p.torque.data();
  const double* __restrict im = p.inv_mass.data();
  const double* __restrict ii = p.inv_inertia.data();
#pragma omp parallel for simd schedule(static) num_threads(threads)
  for (long long i = 0; i < n; ++i) {
    vx[i] += h * fx[i] * im[i];
    vy[i] += h * fy[i] * im[i];
    om[i] += h * tq[i] * ii[i];
  }
}

double drift(Particles& p, const LeesEdwardsBox& old_box, const LeesEdwardsBox& box, CellRescale scale, double dt,
             DisplacementSinceBuild& moved, int threads) {
  const long long n = static_cast<long long>(p.size());
  const double gd = old_box.shear_rate();
  const double y_mid = 0.5 * old_box.ly();
  double max_d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_d2) num_threads(threads)
  for (long long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    // displacement relative to the mean flow u = gammadot (y - Ly/2) e_x
    moved.dx[i] += (p.vx[i] - gd * (p.y[i] - y_mid)) * dt;
    moved.dy[i] += p.vy[i] * dt;
    max_d2 = std::max(max_d2, moved.dx[i] * moved.dx[i] + moved.dy[i] * moved.dy[i]);
    double x = (p.x[i] + dt * p.vx[i]) * scale.sx;
    double y = (p.y[i] + dt * p.vy[i]) * scale.sy;
    box.wrap(x, y, p.vx[i]);
    p.x[i] = x;
    p.y[i] = y;
  }
  return std::sqrt(max_d2);
}

}  // namespace grainflow
