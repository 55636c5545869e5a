#include "grainflow/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <cmath>

#include "grainflow/core/parallel.hpp"

namespace grainflow {

void kick_range(Particles& p, double h, std::size_t lo, std::size_t hi) {
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict om = p.omega.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict tq = p.torque.data();
  const double* __restrict im = p.inv_mass.data();
  const double* __restrict ii = p.inv_inertia.data();
#pragma omp simd
  for (std::size_t i = lo; i < hi; ++i) {
    vx[i] += h * fx[i] * im[i];
    vy[i] += h * fy[i] * im[i];
    om[i] += h * tq[i] * ii[i];
  }
}

double drift_range(Particles& p, const LeesEdwardsBox& old_box, const LeesEdwardsBox& box, CellRescale scale, double dt,
                   DisplacementSinceBuild& moved, std::size_t lo, std::size_t hi) {
  const double gd = old_box.shear_rate();
  const double y_mid = 0.5 * old_box.ly();
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  // the mean flow's v_x at the rescaled height: + gammadot (sy - 1) (y - Ly/2)
  const double flow_gain = scale.mean_flow ? gd * (scale.sy - 1.0) : 0.0;
  double* __restrict mdx = moved.dx.data();
  double* __restrict mdy = moved.dy.data();
  double max_d2 = 0.0;
  int left = 0;  // some grain left the cell
  // the wrap is taken out of the loop so that the loop vectorises; few grains cross a
  // boundary in a step, and the scan below finds them
#pragma omp simd reduction(max : max_d2) reduction(| : left)
  for (std::size_t i = lo; i < hi; ++i) {
    // displacement relative to the mean flow u = gammadot (y - Ly/2) e_x
    mdx[i] += (vx[i] - gd * (y[i] - y_mid)) * dt;
    mdy[i] += vy[i] * dt;
    const double d2 = mdx[i] * mdx[i] + mdy[i] * mdy[i];
    max_d2 = d2 > max_d2 ? d2 : max_d2;
    const double xn = (x[i] + dt * vx[i]) * scale.sx;
    const double yd = y[i] + dt * vy[i];
    const double yn = yd * scale.sy;
    vx[i] += flow_gain * (yd - y_mid);
    x[i] = xn;
    y[i] = yn;
    left |= static_cast<int>(!box.contains(xn, yn));
  }
  if (left)
    for (std::size_t i = lo; i < hi; ++i) box.wrap(p.x[i], p.y[i], p.vx[i]);  // a no-op inside the cell
  return max_d2;
}

double kick_and_drift(Particles& p, double h, const LeesEdwardsBox& old_box, const LeesEdwardsBox& box,
                      CellRescale scale, double dt, DisplacementSinceBuild& moved, int threads) {
  double max_d2 = 0.0;
  // one parallel region, no barrier between the two loops: each thread kicks and drifts its
  // block of grains a chunk at a time, so that the drift finds in cache the velocities the kick
  // wrote (at 10^6 grains the 12 arrays streamed are 96 MB, 48 MB a thread on two; a region
  // costs about 4 us on two threads of this machine: docs/performance.md). Each grain's
  // arithmetic is that of a kick over the block and then a drift: the same bits.
#pragma omp parallel num_threads(threads) reduction(max : max_d2)
  {
    const Block b = this_thread_block(p.size());
    for (std::size_t lo = b.lo; lo < b.hi; lo += kGrainChunk) {
      const std::size_t hi = std::min(b.hi, lo + kGrainChunk);
      kick_range(p, h, lo, hi);
      max_d2 = std::max(max_d2, drift_range(p, old_box, box, scale, dt, moved, lo, hi));
    }
  }
  return std::sqrt(max_d2);
}

}  // namespace grainflow
