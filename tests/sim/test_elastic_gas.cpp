// An elastic (e = 1), frictionless gas in a fixed periodic cell conserves energy and momentum.
#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/core/random.hpp"
#include "grainflow/sim/preparation.hpp"
#include "grainflow/sim/simulation.hpp"

using namespace grainflow;

namespace {
double total_energy(const Simulation& sim) {
  // kinetic + elastic energy k_n delta^2 / 2 of every overlapping pair (brute force)
  const Particles& p = sim.particles();
  double e = sim.kinetic_energy();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const ImageDisplacement r = sim.box().minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
      const double delta = p.radius[i] + p.radius[j] - std::hypot(r.dx, r.dy);
      if (delta > 0) e += 0.5 * sim.law().kn * delta * delta;
    }
  return e;
}
}  // namespace

TEST(ElasticGas, ConservesEnergyAndMomentum) {
  PackingSpec ps;
  ps.n = 400;
  ps.initial_fraction = 0.45;
  ps.seed = 3;
  RandomGas gas = random_gas(ps, 1.0);
  Random rng(9);
  for (std::size_t i = 0; i < ps.n; ++i) {
    gas.grains.vx[i] = rng.uniform(-1, 1);
    gas.grains.vy[i] = rng.uniform(-1, 1);
  }
  SimParams sp;
  sp.contact.softness = 1e-3;
  sp.contact.restitution = 1.0;
  sp.contact.friction = 0.0;
  sp.control = CellControl::Fixed;
  sp.threads = 2;
  sp.min_grains_per_thread = 1;  // threaded even at this size
  Simulation sim(sp, gas.grains, gas.box);
  const double e0 = total_energy(sim);
  double px0 = 0, py0 = 0, pscale = 0;
  for (std::size_t i = 0; i < ps.n; ++i) {
    px0 += sim.particles().vx[i] * sim.particles().mass(i);
    py0 += sim.particles().vy[i] * sim.particles().mass(i);
    pscale += std::hypot(sim.particles().vx[i], sim.particles().vy[i]) * sim.particles().mass(i);
  }
  double worst = 0.0;
  for (int block = 0; block < 20; ++block) {
    sim.run_steps(500);  // 10^4 steps in all
    worst = std::max(worst, std::abs(total_energy(sim) - e0) / e0);
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(sim.list_builds(), 5);  // the gas moved: contacts were made and broken
  double px = 0, py = 0;
  for (std::size_t i = 0; i < ps.n; ++i) {
    px += sim.particles().vx[i] * sim.particles().mass(i);
    py += sim.particles().vy[i] * sim.particles().mass(i);
  }
  EXPECT_NEAR(px, px0, 1e-12 * pscale);
  EXPECT_NEAR(py, py0, 1e-12 * pscale);
}
