#pragma once
// Half Verlet list in compressed rows: row i lists the partners j > i (ascending) whose
// minimum-image distance was below r_i + r_j + skin at the last build. A transposed index
// lists the pairs where each particle is the partner, in pair order: the force pass reads
// from it the pairs whose owner ran in an earlier block (Simulation::compute_forces).
#include <cstdint>
#include <vector>

#include "grainflow/core/counting_sort.hpp"
#include "grainflow/geometry/lees_edwards_box.hpp"
#include "grainflow/state/particles.hpp"

namespace grainflow {

struct VerletList {
  std::vector<std::uint32_t> row_start;  // size N+1: pairs of i are [row_start[i], row_start[i+1])
  std::vector<std::uint32_t> partner;    // j of each pair
  std::vector<std::uint32_t> owner;      // i of each pair, for flat loops over pairs
  std::vector<std::uint32_t> col_start;  // size N+1: pairs where p is the partner ...
  std::vector<std::uint32_t> col_pair;   // ... are col_pair[col_start[p] .. col_start[p+1])

  std::size_t pair_count() const { return partner.size(); }

  // Build from positions with a cell list (brute force for cells under 3 x 3 bins).
  // Requires Lx, Ly > 2 (2 r_max + skin), so that at most one image of a pair is in range.
  void build(const Particles& p, const LeesEdwardsBox& box, double skin, int threads);

  // O(N^2) minimum-image reference; the test oracle, and the builder for tiny cells.
  void build_brute_force(const Particles& p, const LeesEdwardsBox& box, double skin);

 private:
  // The compressed rows from count[i] partners of each owner i and the partners themselves, in
  // blocks of consecutive owners (block b's owners all precede block b+1's; each row sorted),
  // on `threads` threads (the same result on any count)
  void finish_rows(const std::vector<std::uint32_t>& count, const std::vector<std::vector<std::uint32_t>>& blocks,
                   int threads);
  // per-thread partners and per-owner counts, kept between builds: a build allocates nothing
  // once they have grown (one vector a grain cost 10^4 allocations a build)
  std::vector<std::vector<std::uint32_t>> blocks_;
  std::vector<std::uint32_t> count_;
  CountingSort columns_;  // the transposed index: the pairs by partner
  CountingSort cells_;    // the build's binning: the grains by cell
  std::vector<std::uint32_t> cell_of_;
};

// Largest pair reach 2 r_max + skin, and the check that the cell is wide enough for it.
double list_reach(const Particles& p, double skin);
void require_cell_fits_list(const LeesEdwardsBox& box, double reach);

}  // namespace grainflow
