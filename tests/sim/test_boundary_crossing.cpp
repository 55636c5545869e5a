// A contact across the Lees-Edwards boundary: found through the image, its relative velocity
// includes the velocity jump, and it keeps its spring when a grain crosses the boundary.
#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/sim/simulation.hpp"

using namespace grainflow;

namespace {
int pair_index(const Simulation& sim, std::uint32_t i, std::uint32_t j) {
  const VerletList& l = sim.pairs();
  for (std::uint32_t k = l.row_start[i]; k < l.row_start[i + 1]; ++k)
    if (l.partner[k] == j) return static_cast<int>(k);
  return -1;
}
}  // namespace

TEST(BoundaryCrossing, ContactKeepsItsSpringAcrossTheBoundary) {
  const double lx = 12.0, ly = 10.0, gd = 0.5, shift = 3.7;
  // grain 0 just below the top, grain 1 just above the bottom; 1's image (k = +1) sits on 0
  Particles p;
  p.resize(2);
  p.set_disk(0, 0.5, 1.0);
  p.set_disk(1, 0.5, 1.0);
  p.x = {5.0, 5.0 + 0.3 - shift};
  p.y = {ly - 0.003, 0.937};  // image of 1 at y = 10.937: dy = 0.94, overlap ~ 0.01
  // both move with the mean flow u = gd (y - Ly/2) plus a small sliding along x and drift up
  for (int g = 0; g < 2; ++g) p.vx[g] = gd * (p.y[g] - 0.5 * ly);
  p.vx[0] += 0.05;
  p.vy = {0.3, 0.25};  // 0 crosses the top during the contact; they approach slowly
  SimParams sp;
  sp.contact.softness = 1e-3;
  sp.contact.friction = 10.0;  // stick: the spring records the sliding history
  sp.steps_per_collision = 200;
  sp.control = CellControl::Fixed;
  sp.sort_every_builds = 0;  // keep grains 0 and 1 in their slots
  LeesEdwardsBox box(lx, ly, gd);
  box.set_shift(shift);
  Simulation sim(sp, p, box);

  const int k0 = pair_index(sim, 0, 1);
  ASSERT_GE(k0, 0) << "the pair across the boundary is in the list";
  bool crossed = false, in_contact_after_crossing = false;
  double xi_prev = sim.history().xi[static_cast<std::size_t>(k0)];
  for (int s = 0; s < 400; ++s) {
    const double y0_before = sim.particles().y[0];
    sim.step();
    const int k = pair_index(sim, 0, 1);
    ASSERT_GE(k, 0);
    const double xi = sim.history().xi[static_cast<std::size_t>(k)];
    if (sim.particles().y[0] < y0_before) crossed = true;
    if (xi == 0.0) break;  // contact over
    // the spring grows with the small sliding velocity; without the velocity jump it would
    // grow by ~(gd Ly - 0.4) dt = 4.6 dt per step (here: 0.41 dt, the mean-flow shear across
    // dy = 0.94), and a lost history would restart it from zero
    if (sim.forces().sliding == 0.0) {
      EXPECT_LT(std::abs(xi - xi_prev), 1.0 * sim.dt()) << "step " << s;
    }
    if (crossed) in_contact_after_crossing = true;
    xi_prev = xi;
  }
  EXPECT_TRUE(crossed);
  EXPECT_TRUE(in_contact_after_crossing);
}
