// Tiling (sim/tiled_packing.hpp): a packing at rest at P repeated tiles x tiles times is at rest
// at P at once, its springs on the right pairs; the jitter leaves it at rest; sheared, the
// copies forget each other.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "grainflow/core/input_error.hpp"
#include "grainflow/sim/preparation.hpp"
#include "grainflow/sim/tiled_packing.hpp"

using namespace grainflow;

namespace {
SimParams fire_params() {
  SimParams params;
  params.contact.restitution = kPreparationRestitution;
  params.steps_per_collision = kFireStepsPerCollision;
  return params;
}

// a packing of n grains brought to rest at P by FIRE, as a saved state
SavedState packed_tile(std::size_t n, std::uint64_t seed, double aspect = 1.0) {
  PackingSpec spec;
  spec.n = n;
  spec.seed = seed;
  spec.aspect = aspect;
  spec.initial_fraction = kFireInitialFraction;
  RandomGas gas = random_gas(spec, 1.0);
  Simulation sim(fire_params(), std::move(gas.grains), gas.box);
  EXPECT_TRUE(compress_to_pressure(sim, 500.0, {}, nullptr, PreparationMethod::Fire).converged);
  sim.set_shear_rate(0.0);
  return state_from_json(state_to_json(sim, {}), "the tile");
}

std::unique_ptr<Simulation> simulation_of(SavedState s) {
  auto sim = std::make_unique<Simulation>(fire_params(), std::move(s.grains), s.box);
  restore_history(*sim, s);
  sim->refresh();
  return sim;
}

std::size_t springs_held(const Simulation& sim) {
  std::size_t held = 0;
  for (std::size_t k = 0; k < sim.history().xi.size(); ++k) held += sim.history().holds(k);
  return held;
}
}  // namespace

TEST(TiledPacking, CopiesOfAPackingAtRestAreAtRestAtPAtOnce) {
  const SavedState tile = packed_tile(400, 3);
  {  // a cell twice as wide as high: the seams in x and in y are not interchangeable
    const SavedState wide = packed_tile(400, 3, 2.0);
    const auto one = simulation_of(wide);
    const auto big = simulation_of(tiled_state(wide, 2, 0.0, 3));
    EXPECT_DOUBLE_EQ(big->box().lx() / big->box().ly(), wide.box.lx() / wide.box.ly());
    EXPECT_EQ(springs_held(*big), 4u * springs_held(*one));
    EXPECT_NEAR(rms_net_force(*big), rms_net_force(*one), 1e-9);
  }
  const auto one = simulation_of(tile);
  const int k = 3;
  const SavedState tiled = tiled_state(tile, k, 0.0, 3);
  ASSERT_EQ(tiled.grains.size(), 9u * 400u);
  EXPECT_DOUBLE_EQ(tiled.box.lx(), 3.0 * tile.box.lx());
  EXPECT_EQ(tiled.pair_i.size(), 9u * tile.pair_i.size());
  const auto big = simulation_of(tiled);
  // every spring found its pair: one across a seam put on the wrong copy would not be in range
  EXPECT_EQ(springs_held(*big), 9u * springs_held(*one));
  EXPECT_EQ(big->forces().contacts, 9 * one->forces().contacts);
  // the same stresses and the same net forces as the tile, to rounding
  EXPECT_NEAR(big->stress().xx, one->stress().xx, 1e-9);
  EXPECT_NEAR(big->stress().yy, one->stress().yy, 1e-9);
  EXPECT_NEAR(rms_net_force(*big), rms_net_force(*one), 1e-9);
  EXPECT_LT(rms_net_force(*one), kFireForceTolerance);
  // the copies' leftover creep is the tile's, grain by grain (the ids found through the sort)
  EXPECT_NEAR(tile_copy_correlation(big->particles(), big->box(), k), 1.0, 1e-12);
}

TEST(TiledPacking, TheJitterLeavesThePackingAtRestAndTheCopiesApart) {
  const SavedState tile = packed_tile(400, 5);
  const auto one = simulation_of(tile);
  const auto big = simulation_of(tiled_state(tile, 2, kTileJitter, 5));
  EXPECT_LT(rms_net_force(*big), kFireForceTolerance);
  EXPECT_NEAR(rms_net_force(*big), rms_net_force(*one), 1e-3);
  EXPECT_NEAR(big->stress().yy, one->stress().yy, 1e-4);
  // every copy displaced from the tile by at most the jitter, and each differently (grains found by id:
  // the simulation sorts them into other slots)
  const Particles& p = big->particles();
  std::vector<std::size_t> slot(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) slot[p.id[k]] = k;
  const Particles& g = tile.grains;
  std::size_t moved = 0, alike = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const std::uint32_t id = g.id[k];
    for (std::size_t t = 0; t < 4; ++t) {
      const std::size_t s = slot[t * 400 + id];
      ASSERT_TRUE(big->box().contains(p.x[s], p.y[s]));
      // the displacement from the tile's grain, minimum-imaged in the tiled cell
      const ImageDisplacement d =
          big->box().minimum_image(p.x[s] - g.x[k] - static_cast<double>(t % 2) * tile.box.lx(),
                                   p.y[s] - g.y[k] - static_cast<double>(t / 2) * tile.box.ly());
      EXPECT_LE(std::fabs(d.dx), kTileJitter * (1.0 + 1e-6) + 1e-12);
      EXPECT_LE(std::fabs(d.dy), kTileJitter * (1.0 + 1e-6) + 1e-12);
      moved += std::hypot(d.dx, d.dy) > 1e-10;
    }
    alike += p.x[slot[id]] - g.x[k] == p.x[slot[400 + id]] - g.x[k] - tile.box.lx();
  }
  EXPECT_GT(moved, 4u * 400u * 95u / 100u);  // by more than rounding, nearly all
  EXPECT_LT(alike, 4u);
  EXPECT_THROW(tiled_state(tile, 0, 0.0, 1), InputError);
}

// The copies' memory of each other is the flow's chaos amplifying the jitter: it lasts tens of
// t_i, less than a strain unit at I <= 0.1 (2000 grains, the correlation sampled every 0.5 t_i:
// at I = 0.1 first below 0.5 after 6 t_i and within +-0.05 from 10 t_i; at I = 0.01 below 0.5
// after 10 t_i, then 0.15-0.2 to 40 t_i and 0.05 at 50-60 t_i). Measured once with this test
// changed, not kept (46 s): at I = 0.001 0.04 at the first sample, 50 t_i; rounding alone,
// without the jitter, 13 t_i at I = 0.1.
TEST(TiledPacking, ShearedCopiesForgetEachOtherWithinAStrainUnit) {
  const SavedState tile = packed_tile(500, 7);
  for (const double gd : {0.1, 0.01}) {
    auto sim = simulation_of(tiled_state(tile, 2, kTileJitter, 7));
    start_shear(*sim, gd, 10.0);
    const auto steps = static_cast<std::int64_t>(std::ceil(0.5 / sim->dt()));  // samples every 0.5 t_i
    double first_apart = -1.0, late_sum = 0.0;
    int late = 0;
    // at I = 0.01 a slower tail (0.35-0.4 at 10-17 t_i, 0.15-0.2 at 20-40): its mean over [40, 60] t_i
    const double late_from = gd > 0.05 ? 20.0 : 40.0, late_bound = gd > 0.05 ? 0.1 : 0.15;
    for (int k = 1; k <= (gd > 0.05 ? 60 : 120); ++k) {
      sim->run_steps(steps);
      const double c = tile_copy_correlation(sim->particles(), sim->box(), 2), t = 0.5 * k;
      if (k == 1) {
        EXPECT_GT(c, 0.8) << "at I = " << gd << ": the copies start alike";
      }
      if (first_apart < 0.0 && c < 0.5) first_apart = t;
      if (t > late_from) {
        late_sum += c;
        ++late;
      }
    }
    // the figures docs/model.md quotes
    std::printf("I = %g: copies' correlation first below 0.5 after %g t_i, mean %.3f after %g t_i\n", gd, first_apart,
                late_sum / late, late_from);
    EXPECT_GT(first_apart, 0.0) << "I = " << gd;
    EXPECT_LT(first_apart, gd > 0.05 ? 10.0 : 15.0) << "I = " << gd;
    EXPECT_LT(std::fabs(late_sum / late), late_bound) << "I = " << gd << ": still alike after " << late_from << " t_i";
  }
}
