#include <gtest/gtest.h>

#include <cmath>

#include <set>
#include <utility>

#include "grainflow/core/random.hpp"
#include "grainflow/neighbor/rebuild_criterion.hpp"
#include "grainflow/neighbor/verlet_list.hpp"

using namespace grainflow;

namespace {
Particles random_disks(std::size_t n, double lx, double ly, Random& rng) {
  Particles p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.set_disk(i, 0.5 * rng.uniform(0.8, 1.2), 1.0);
    p.x[i] = rng.uniform(0, lx);
    p.y[i] = rng.uniform(0, ly);
  }
  return p;
}

// oracle independent of the box's minimum-image code: every explicit image
std::set<std::pair<std::uint32_t, std::uint32_t>> oracle_pairs(const Particles& p, const LeesEdwardsBox& b,
                                                               double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j)
      for (int k = -1; k <= 1; ++k)
        for (int m = -2; m <= 2; ++m) {
          const double dx = p.x[j] + k * b.shift() + m * b.lx() - p.x[i], dy = p.y[j] + k * b.ly() - p.y[i];
          const double reach = p.radius[i] + p.radius[j] + skin;
          if (dx * dx + dy * dy < reach * reach) out.insert({i, j});
        }
  return out;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> list_pairs(const VerletList& l) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t k = 0; k < l.pair_count(); ++k) out.insert({l.owner[k], l.partner[k]});
  return out;
}
}  // namespace

TEST(VerletList, EqualsBruteForceAtRandomStrainsAndShifts) {
  Random rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const double lx = rng.uniform(8, 25), ly = rng.uniform(8, 25);
    LeesEdwardsBox box(lx, ly, 0.1);
    box.set_shift(rng.uniform(0, 5) * lx);  // strains well past one full period of the shift
    Particles p = random_disks(300, lx, ly, rng);
    VerletList list;
    list.build(p, box, 0.2, 2);
    EXPECT_EQ(list_pairs(list), oracle_pairs(p, box, 0.2)) << "trial " << trial << " shift " << box.shift();
    EXPECT_EQ(list.pair_count(), list_pairs(list).size()) << "duplicate pairs";
  }
}

// Grains at the cell's edges: just below Lx where x / w_x rounds to the number of bins (cells
// chosen so that it does), at x = 0, and just below Ly, each a partner of lower-numbered grains
// across both boundaries, under a shift. The scan reads a candidate's image from its bin's
// place, so an edge grain put in the wrong bin would be lost to them.
TEST(VerletList, GrainsAtTheCellsEdgesKeepTheirPartners) {
  Random rng(17);
  int rounding_cells = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Particles p = random_disks(300, 1.0, 1.0, rng);
    const double reach = list_reach(p, 0.2);
    double lx = rng.uniform(8, 25);
    const double ly = rng.uniform(8, 25);
    for (int tries = 0; tries < 100000; ++tries, lx += 1e-7) {  // a width where x / w_x reaches nx
      const double nx = std::floor(lx / reach);
      if (std::floor(std::nextafter(lx, 0.0) / (lx / nx)) == nx) break;
    }
    const double nx = std::floor(lx / reach);
    rounding_cells += std::floor(std::nextafter(lx, 0.0) / (lx / nx)) == nx;
    for (std::size_t i = 0; i < p.size(); ++i) p.x[i] *= lx, p.y[i] *= ly;
    LeesEdwardsBox box(lx, ly, 0.1);
    box.set_shift(rng.uniform(0, 3) * lx);
    const double edge_x[] = {std::nextafter(lx, 0.0), 0.0, std::nextafter(lx, 0.0), rng.uniform(0, lx)};
    const double edge_y[] = {rng.uniform(0, ly), rng.uniform(0, ly), std::nextafter(ly, 0.0), std::nextafter(ly, 0.0)};
    for (std::size_t e = 0; e < 4; ++e) {
      const std::size_t g = 290 + e;  // the edge grain; its partners below it in number
      p.x[g] = edge_x[e], p.y[g] = edge_y[e];
      p.x[10 + e] = std::fmod(edge_x[e] + 0.5, lx), p.y[10 + e] = edge_y[e];  // across x
      double xs = std::fmod(edge_x[e] - box.shift() + 0.3, lx);               // across y, through the shift
      p.x[20 + e] = xs < 0.0 ? xs + lx : xs;
      p.y[20 + e] = std::fmod(edge_y[e] + 0.6, ly);
    }
    VerletList list;
    list.build(p, box, 0.2, 2);
    const auto want = oracle_pairs(p, box, 0.2);
    EXPECT_EQ(list_pairs(list), want) << "trial " << trial;
    for (std::uint32_t e = 0; e < 4; ++e)
      EXPECT_TRUE(want.count({10 + e, 290 + e})) << "the test's own partner, trial " << trial;
  }
  EXPECT_GE(rounding_cells, 3);  // the case the test is for (5 of these 20 cells; the modulo failed them)
}

TEST(VerletList, BruteForceBuilderAgreesWithCellBuilder) {
  Random rng(5);
  LeesEdwardsBox box(15, 12, 0.3);
  box.set_shift(6.1);
  Particles p = random_disks(200, 15, 12, rng);
  VerletList a, b;
  a.build(p, box, 0.3, 1);
  b.build_brute_force(p, box, 0.3);
  EXPECT_EQ(a.partner, b.partner);
  EXPECT_EQ(a.row_start, b.row_start);
}

TEST(VerletList, RowsAscendAndTransposeIndexesEveryPairOnce) {
  Random rng(3);
  LeesEdwardsBox box(12, 12, 0.0);
  Particles p = random_disks(150, 12, 12, rng);
  VerletList l;
  l.build(p, box, 0.2, 1);
  std::vector<int> seen(l.pair_count(), 0);
  for (std::size_t j = 0; j < p.size(); ++j)
    for (std::uint32_t m = l.col_start[j]; m < l.col_start[j + 1]; ++m) {
      EXPECT_EQ(l.partner[l.col_pair[m]], j);
      ++seen[l.col_pair[m]];
    }
  for (int s : seen) EXPECT_EQ(s, 1);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = l.row_start[i]; k + 1 < l.row_start[i + 1]; ++k) EXPECT_LT(l.partner[k], l.partner[k + 1]);
}

TEST(VerletList, RefusesACellNarrowerThanTwiceThePairReach) {
  Random rng(1);
  LeesEdwardsBox box(2.0, 20.0, 0.0);
  Particles p = random_disks(4, 2.0, 20.0, rng);
  VerletList l;
  EXPECT_ANY_THROW(l.build(p, box, 0.2, 1));
}

TEST(RebuildCriterion, CountsDisplacementShearAndDilation) {
  // skin 0.2, longest contact 2.4
  EXPECT_FALSE(list_is_stale(0.09, 0.0, 0.0, 2.4, 0.2));
  EXPECT_TRUE(list_is_stale(0.1, 0.0, 0.0, 2.4, 0.2));
  // pure shear: 0.2 / 2.4 of strain spends the skin through the mean flow alone
  EXPECT_FALSE(list_is_stale(0.0, 0.08, 0.0, 2.4, 0.2));
  EXPECT_TRUE(list_is_stale(0.0, 0.084, 0.0, 2.4, 0.2));
  EXPECT_TRUE(list_is_stale(0.0, 0.0, 0.08, 2.4, 0.2));
}

// Issue 32: the rows, the owners and the transposed index are assembled on several threads;
// they must be the one-thread list to the last index (the transposed index's columns ascend in
// pair order however the pairs were split among the threads).
TEST(VerletList, TheListIsTheSameOnOneTwoAndThreeThreads) {
  Random rng(8);
  LeesEdwardsBox box(40, 30, 0.2);
  box.set_shift(13.7);
  Particles p = random_disks(1500, 40, 30, rng);
  VerletList one;
  one.build(p, box, 0.2, 1);
  for (int threads : {2, 3}) {
    VerletList many;
    many.build(p, box, 0.2, threads);
    EXPECT_EQ(many.row_start, one.row_start) << threads;
    EXPECT_EQ(many.partner, one.partner) << threads;
    EXPECT_EQ(many.owner, one.owner) << threads;
    EXPECT_EQ(many.col_start, one.col_start) << threads;
    EXPECT_EQ(many.col_pair, one.col_pair) << threads;
  }
  for (std::size_t j = 0; j < p.size(); ++j)  // a column's pairs in ascending pair order
    for (std::uint32_t m = one.col_start[j]; m + 1 < one.col_start[j + 1]; ++m) EXPECT_LT(one.col_pair[m], one.col_pair[m + 1]);
}
