// The engine's force evaluation (half Verlet list, a contact test pass, a branch-free force
// pass over the touching pairs, a fixed-order gather) against the plainest possible one: every
// pair of grains, minimum image found by trying all nine images, the contact law applied where
// the disks overlap, forces added pair by pair.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "grainflow/contact/contact_force.hpp"
#include "grainflow/core/select.hpp"
#include "grainflow/run/shear_run.hpp"

using namespace grainflow;

namespace {

struct Reference {
  std::vector<double> fx, fy, torque;
  double virial_xy = 0.0, virial_yy = 0.0;
  int contacts = 0, sliding = 0;
};

// one evaluation with springs held (spring_dt = 0), as Simulation::refresh() does
Reference brute_force(const Simulation& sim, const std::map<std::pair<std::uint32_t, std::uint32_t>, double>& springs) {
  const Particles& p = sim.particles();
  const LeesEdwardsBox& box = sim.box();
  const ContactLaw& law = sim.law();
  const std::size_t n = p.size();
  Reference ref{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      // the nearest of the nine images of j, with its Lees-Edwards offset and velocity
      double best = INFINITY, dx = 0, dy = 0, vjx = 0;
      for (int k = -1; k <= 1; ++k)
        for (int m = -1; m <= 1; ++m) {
          const double ix = p.x[j] + k * box.shift() + m * box.lx(), iy = p.y[j] + k * box.ly();
          const double d2 = (ix - p.x[i]) * (ix - p.x[i]) + (iy - p.y[i]) * (iy - p.y[i]);
          if (d2 < best) {
            best = d2;
            dx = ix - p.x[i];
            dy = iy - p.y[i];
            vjx = p.vx[j] + k * box.velocity_jump();
          }
        }
      const double dist = std::sqrt(best);
      if (dist >= p.radius[i] + p.radius[j]) continue;
      const auto it = springs.find({i, j});
      double xi = it == springs.end() ? 0.0 : it->second;
      const PairKinematics kin = pair_kinematics(dx, dy, dist, p.radius[i], p.radius[j], p.vx[i] - vjx,
                                                 p.vy[i] - p.vy[j], p.omega[i], p.omega[j]);
      const double m_eff = p.mass(i) * p.mass(j) / (p.mass(i) + p.mass(j));
      const ContactForce f = contact_force(law, law.damping(m_eff), kin, 0.0, xi);
      const double fxi = -f.fn * kin.nx - f.ft * kin.ny, fyi = -f.fn * kin.ny + f.ft * kin.nx;
      ref.fx[i] += fxi;
      ref.fy[i] += fyi;
      ref.fx[j] -= fxi;
      ref.fy[j] -= fyi;
      ref.torque[i] += p.radius[i] * f.ft;
      ref.torque[j] += p.radius[j] * f.ft;
      ref.virial_xy -= fxi * dy;
      ref.virial_yy -= fyi * dy;
      if (f.fn > 0.0) {
        ++ref.contacts;
        if (f.sliding) ++ref.sliding;
      }
    }
  return ref;
}

// n grains on `threads` threads; `keep`: every pair's force in its slot, or (as most steps of
// a run) only those into later blocks of the force pass (force_block_grains)
void expect_brute_force_sums(std::size_t n, int threads, bool keep, int steps) {
  SCOPED_TRACE(std::to_string(n) + " grains, " + std::to_string(threads) + " threads, keep " + std::to_string(keep));
  ShearRunSpec s;
  s.inertial_number = 0.3;  // fast flow: many springs at the Coulomb limit
  s.n = n;
  s.seed = 11;
  s.threads = threads;
  s.min_grains_per_thread = 1;
  nlohmann::json prep;
  auto sim = prepare_shear(s, prep);
  sim->keep_pair_forces(keep);
  sim->run_steps(steps);  // springs loaded, grains across the Lees-Edwards boundary
  // present springs by pair, then re-evaluate the present state with the springs held
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> springs;
  for (std::size_t k = 0; k < sim->pairs().pair_count(); ++k)
    if (sim->history().xi[k] != 0.0) springs[{sim->pairs().owner[k], sim->pairs().partner[k]}] = sim->history().xi[k];
  sim->refresh();
  const Reference ref = brute_force(*sim, springs);

  ASSERT_GT(ref.contacts, static_cast<int>(n / 4));
  ASSERT_GT(ref.sliding, 0);  // the slip branch is exercised
  EXPECT_EQ(sim->forces().contacts, ref.contacts);
  EXPECT_EQ(sim->forces().sliding, ref.sliding);
  const Particles& p = sim->particles();
  double scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) scale = std::max(scale, std::abs(ref.fx[i]) + std::abs(ref.fy[i]));
  for (std::size_t i = 0; i < p.size(); ++i) {
    // only the order of the sums differs
    EXPECT_NEAR(p.fx[i], ref.fx[i], 1e-12 * scale) << "grain " << i;
    EXPECT_NEAR(p.fy[i], ref.fy[i], 1e-12 * scale) << "grain " << i;
    EXPECT_NEAR(p.torque[i], ref.torque[i], 1e-12 * scale) << "grain " << i;
  }
  const double area = sim->box().area();
  EXPECT_NEAR(sim->forces().contact.xy, ref.virial_xy / area, 1e-12 * std::abs(ref.virial_yy / area));
  EXPECT_NEAR(sim->forces().contact.yy, ref.virial_yy / area, 1e-12 * std::abs(ref.virial_yy / area));
  // a pair that does not touch keeps no spring
  for (std::size_t k = 0; k < sim->pairs().pair_count(); ++k)
    if (sim->history().xi[k] != 0.0) {
      const std::uint32_t i = sim->pairs().owner[k], j = sim->pairs().partner[k];
      const ImageDisplacement r = sim->box().minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
      EXPECT_LT(std::hypot(r.dx, r.dy), p.radius[i] + p.radius[j]);
    }
  // the slots hold every pair's force only when kept
  EXPECT_EQ(sim->pair_forces_kept(), keep);
  if (!keep) {
    EXPECT_THROW(sim->pair_fx(), std::logic_error);
  }
}

}  // namespace

TEST(PairForces, MatchEveryPairSummedByBruteForceInAShearedPacking) {
  expect_brute_force_sums(400, 1, true, 4000);  // one block of the force pass
  // 2000 grains: four blocks of 512, pairs across their edges into later blocks; every slot
  // kept on one thread, only the later blocks' (a run's steps) on two
  ASSERT_EQ(force_block_grains(2000), 512u);
  expect_brute_force_sums(2000, 1, true, 1500);
  expect_brute_force_sums(2000, 2, false, 1500);
}

TEST(Select, ReturnsEitherValueBitForBit) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(select(true, -0.0, 1.0)), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(select(false, 1.0, -0.0)), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_TRUE(std::isnan(select(true, NAN, 2.0)));
  EXPECT_EQ(select(false, NAN, 2.0), 2.0);
  EXPECT_EQ(select(true, INFINITY, 0.0), INFINITY);
}
