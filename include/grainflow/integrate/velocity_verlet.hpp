#pragma once
// Velocity Verlet for translation and rotation (second order; Allen & Tildesley 2017 sec 3.2):
//   v += (dt/2) F/m, omega += (dt/2) T/I;  x += dt v;  F = F(x);  v += (dt/2) F/m, ...
// The drift also applies the cell's affine rescaling and the Lees-Edwards wrap, and records
// each grain's displacement relative to the mean flow for the Verlet rebuild criterion.
// Each part works on a range of grains, so that a caller can run several parts over one
// block of grains inside one parallel region.
#include <cstddef>

#include "grainflow/geometry/lees_edwards_box.hpp"
#include "grainflow/neighbor/rebuild_criterion.hpp"
#include "grainflow/state/particles.hpp"

namespace grainflow {

// v += h F/m and omega += h T/I for grains [lo, hi)
void kick_range(Particles& p, double h, std::size_t lo, std::size_t hi);

struct CellRescale {
  double sx = 1.0, sy = 1.0;  // affine factors L_new/L_old applied this step
  // the mean shear flow gammadot (y - Ly/2) e_x follows the rescale of y: v_x gains
  // gammadot (sy - 1) (y - Ly/2), so that the velocity relative to the mean flow is kept and
  // the grains' velocities stay consistent with the Lees-Edwards jump gammadot Ly of the new
  // height. Without it every change of Ly adds a slip gammadot dLy across y = 0 alone
  // (docs/model.md "Homogeneity").
  bool mean_flow = true;
};

// x += dt v, then the affine rescale (and with it the mean flow's part of v_x), then the wrap
// into `box` (already updated to the new lengths and shift), for grains [lo, hi). `old_box` gives the mean flow used
// for the non-affine displacement. Returns the largest squared non-affine displacement since the last list build among
// them [d^2].
double drift_range(Particles& p, const LeesEdwardsBox& old_box, const LeesEdwardsBox& box, CellRescale scale, double dt,
                   DisplacementSinceBuild& moved, std::size_t lo, std::size_t hi);

// The half kick by h, then the drift, for all grains on `threads` threads. Returns the
// largest non-affine displacement since the last list build [d].
double kick_and_drift(Particles& p, double h, const LeesEdwardsBox& old_box, const LeesEdwardsBox& box,
                      CellRescale scale, double dt, DisplacementSinceBuild& moved, int threads);

}  // namespace grainflow
