#include "grainflow/neighbor/verlet_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/parallel.hpp"

namespace grainflow {

double list_reach(const Particles& p, double skin) {
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  return 2.0 * r_max + skin;
}

void require_cell_fits_list(const LeesEdwardsBox& box, double reach) {
  if (!(box.lx() > 2.0 * reach && box.ly() > 2.0 * reach))
    throw InputError("N", "cell " + std::to_string(box.lx()) + " x " + std::to_string(box.ly()) +
                              " is narrower than twice the pair reach " + std::to_string(reach) +
                              " [d]; use more grains");
}

namespace {

inline bool in_reach(const Particles& p, const LeesEdwardsBox& box, std::size_t i, std::size_t j, double skin) {
  const ImageDisplacement r = box.minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
  const double reach = p.radius[i] + p.radius[j] + skin;
  return r.dx * r.dx + r.dy * r.dy < reach * reach;
}

}  // namespace

void VerletList::finish_rows(const std::vector<std::uint32_t>& count,
                             const std::vector<std::vector<std::uint32_t>>& blocks, int threads) {
  const std::size_t n = count.size();
  row_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] = row_start[i] + count[i];
  partner.resize(row_start[n]);
  owner.resize(row_start[n]);
  std::vector<std::size_t> block_at(blocks.size() + 1, 0);
  for (std::size_t b = 0; b < blocks.size(); ++b) block_at[b + 1] = block_at[b] + blocks[b].size();
  const auto rows = static_cast<long long>(n), n_blocks = static_cast<long long>(blocks.size());
  const int t_count = std::max(1, threads);
#pragma omp parallel num_threads(t_count)
  {
#pragma omp for schedule(static) nowait
    for (long long b = 0; b < n_blocks; ++b)
      std::copy(blocks[b].begin(), blocks[b].end(), partner.begin() + static_cast<long>(block_at[b]));
#pragma omp for schedule(static)
    for (long long i = 0; i < rows; ++i)
      std::fill(owner.begin() + row_start[i], owner.begin() + row_start[i + 1], static_cast<std::uint32_t>(i));
  }
  // The transposed index: the pairs by partner, pair order ascending within a column (a stable
  // counting sort: core/counting_sort.hpp)
  columns_.sort(partner.data(), partner.size(), n, t_count);
  col_start.swap(columns_.start);  // the sort's buffers take the old index, to be reused
  col_pair.swap(columns_.order);
}

void VerletList::build_brute_force(const Particles& p, const LeesEdwardsBox& box, double skin) {
  const std::size_t n = p.size();
  count_.assign(n, 0);
  blocks_.resize(1);
  blocks_[0].clear();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (in_reach(p, box, i, j, skin)) {
        blocks_[0].push_back(static_cast<std::uint32_t>(j));
        ++count_[i];
      }
  finish_rows(count_, blocks_, 1);
}

void VerletList::build(const Particles& p, const LeesEdwardsBox& box, double skin, int threads) {
  const std::size_t n = p.size();
  const double reach = list_reach(p, skin);
  require_cell_fits_list(box, reach);
  // bins at least one reach wide, so the 3 x 3 stencil (shifted across y) covers the reach
  const int nx = static_cast<int>(std::floor(box.lx() / reach));
  const int ny = static_cast<int>(std::floor(box.ly() / reach));
  if (nx < 3 || ny < 3) {
    build_brute_force(p, box, skin);
    return;
  }
  const double wx = box.lx() / nx, wy = box.ly() / ny;
  auto column_of = [&](double x) {
    int c = static_cast<int>(std::floor(x / wx)) % nx;
    return c < 0 ? c + nx : c;
  };
  auto row_of = [&](double y) { return std::clamp(static_cast<int>(std::floor(y / wy)), 0, ny - 1); };

  // bin the particles (a counting sort by cell: core/counting_sort.hpp), on one thread: on
  // two its scattered writes made the neighbour phase 19% slower at 10^6 grains
  // (docs/performance.md "Large cells")
  const std::size_t n_cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) cell_of_[i] = static_cast<std::uint32_t>(row_of(p.y[i]) * nx + column_of(p.x[i]));
  cells_.sort(cell_of_.data(), n, n_cells, 1);
  // plain pointers in locals: through the members the scan may reload them after every store
  const std::uint32_t *cell_of = cell_of_.data(), *cell_start = cells_.start.data(), *cell_members = cells_.order.data();

  // the partners j > i in reach of particle i among the members of cells [lo, hi] (adjacent
  // cells of one row), appended to out; a branch-free compaction (the tests are random: a
  // branch on them mispredicted)
  auto scan_cells = [&](std::size_t i, std::size_t lo, std::size_t hi, std::vector<std::uint32_t>& out) {
    std::size_t at = out.size();
    out.resize(at + (cell_start[hi + 1] - cell_start[lo]));
    for (std::uint32_t m = cell_start[lo]; m < cell_start[hi + 1]; ++m) {
      const std::uint32_t j = cell_members[m];
      out[at] = j;
      at +=
          static_cast<std::size_t>(static_cast<unsigned>(j > i) & static_cast<unsigned>(in_reach(p, box, i, j, skin)));
    }
    out.resize(at);
  };
  // the partners j > i in reach of particle i, appended to out: i scans 3 rows of bins; a row
  // across the y boundary is offset by the shift
  auto scan_partners = [&](std::size_t i, std::vector<std::uint32_t>& out) {
    const int cy = static_cast<int>(cell_of[i]) / nx;
    for (int dyc = -1; dyc <= 1; ++dyc) {
      int row = cy + dyc;
      double x_offset = 0.0;
      if (row < 0) {  // partners in the top row are seen through image k = -1 at x - shift
        row += ny;
        x_offset = box.shift();
      } else if (row >= ny) {  // partners in the bottom row, image k = +1 at x + shift
        row -= ny;
        x_offset = -box.shift();
      }
      const double xc = p.x[i] + x_offset;
      int c_lo = static_cast<int>(std::floor((xc - reach) / wx));
      int c_hi = static_cast<int>(std::floor((xc + reach) / wx));
      // columns c_lo..c_hi (at most 3 <= nx: bins are a reach wide) are one run of adjacent
      // cells, or two where they wrap in x; a run's members are contiguous in cell_members, so
      // each run is one loop (a loop a cell, of about two grains each, made the list build
      // 1.5x as slow: docs/performance.md)
      const int wraps = (c_lo >= 0 ? c_lo / nx : -((nx - 1 - c_lo) / nx));  // floor(c_lo / nx)
      c_lo -= wraps * nx;
      c_hi -= wraps * nx;
      const std::size_t first = static_cast<std::size_t>(row) * static_cast<std::size_t>(nx);
      if (c_hi < nx) {
        scan_cells(i, first + static_cast<std::size_t>(c_lo), first + static_cast<std::size_t>(c_hi), out);
      } else {
        scan_cells(i, first + static_cast<std::size_t>(c_lo), first + static_cast<std::size_t>(nx - 1), out);
        scan_cells(i, first, first + static_cast<std::size_t>(c_hi - nx), out);
      }
    }
  };
  // Each thread appends the partners of its block of owners to its own vector, each row sorted,
  // so the blocks laid end to end in thread order are the rows in owner order.
  count_.assign(n, 0);
  blocks_.resize(static_cast<std::size_t>(std::max(threads, 1)));
  for (auto& b : blocks_) b.clear();
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::uint32_t>& out = blocks_[static_cast<std::size_t>(omp_get_thread_num())];
    const Block mine = this_thread_block(n);
    for (std::size_t i = mine.lo; i < mine.hi; ++i) {
      const std::size_t first = out.size();
      scan_partners(i, out);
      std::sort(out.begin() + static_cast<long>(first), out.end());
      count_[i] = static_cast<std::uint32_t>(out.size() - first);
    }
  }
  finish_rows(count_, blocks_, threads);
}

}  // namespace grainflow
