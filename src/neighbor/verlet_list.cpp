#include "grainflow/neighbor/verlet_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/parallel.hpp"

namespace grainflow {

double list_reach(const Particles& p, double skin) {
  // four running maxima: one chain waited on each compare (a max is exact in any order)
  double m[4] = {0.0, 0.0, 0.0, 0.0};
  const std::size_t n = p.radius.size();
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (std::size_t k = 0; k < 4; ++k) m[k] = std::max(m[k], p.radius[i + k]);
  for (; i < n; ++i) m[0] = std::max(m[0], p.radius[i]);
  return 2.0 * std::max(std::max(m[0], m[1]), std::max(m[2], m[3])) + skin;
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
  // Grains are in the cell, 0 <= x < Lx and 0 <= y < Ly (LeesEdwardsBox::wrap), and a bin holds
  // the grains of its own span: the scan below reads a candidate's image from its bin's place in
  // the stencil. A grain just below Lx whose x / wx rounds to nx belongs to the last column (a
  // modulo would have put it in the first, an Lx away); clamped, as the rows always were. (The
  // modulo's integer division had also been half the binning's time.)
  auto column_of = [&](double x) { return std::clamp(static_cast<int>(std::floor(x / wx)), 0, nx - 1); };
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

  // The partners j > i in reach of grain i among the members of cells [lo, hi] (adjacent cells
  // of one row), whose image near i is (x_j + ox, y_j + oy): the stencil knows which image of
  // each cell it scans, so no minimum image is rounded per candidate. (In a cell at least twice
  // the reach wide the image within reach is unique, so this is the minimum image's test but for
  // the last bit of a pair exactly at the reach, which is not touching either way.) Written at
  // out[at...] without a branch on the test (random: a branch mispredicted), out sized ahead.
  const double* px = p.x.data();
  const double* py = p.y.data();
  const double* pr = p.radius.data();
  auto scan_cells = [&](std::size_t i, double ox, double oy, std::size_t lo, std::size_t hi, std::uint32_t* out,
                        std::size_t at) {
    const double xi = px[i] - ox, yi = py[i] - oy, ri = pr[i] + skin;
    for (std::uint32_t m = cell_start[lo]; m < cell_start[hi + 1]; ++m) {
      const std::uint32_t j = cell_members[m];
      const double dx = px[j] - xi, dy = py[j] - yi, reach_ij = ri + pr[j];
      out[at] = j;
      at += static_cast<std::size_t>(static_cast<unsigned>(j > i) &
                                     static_cast<unsigned>(dx * dx + dy * dy < reach_ij * reach_ij));
    }
    return at;
  };
  // the partners j > i in reach of grain i, written from out[at]: i scans 3 rows of bins; a row
  // across the y boundary is offset by the shift; returns the end
  auto scan_partners = [&](std::size_t i, std::uint32_t* out, std::size_t at) {
    const int cy = static_cast<int>(cell_of[i]) / nx;
    for (int dyc = -1; dyc <= 1; ++dyc) {
      int row = cy + dyc;
      double x_offset = 0.0, oy = 0.0;
      if (row < 0) {  // partners in the top row are seen through image k = -1 at (x - shift, y - Ly)
        row += ny;
        x_offset = box.shift();
        oy = -box.ly();
      } else if (row >= ny) {  // partners in the bottom row, image k = +1 at (x + shift, y + Ly)
        row -= ny;
        x_offset = -box.shift();
        oy = box.ly();
      }
      const double xc = px[i] + x_offset;
      int c_lo = static_cast<int>(std::floor((xc - reach) / wx));
      int c_hi = static_cast<int>(std::floor((xc + reach) / wx));
      // columns c_lo..c_hi (at most 3 <= nx: bins are a reach wide) are one run of adjacent
      // cells, or two where they wrap in x; a run's members are contiguous in cell_members, so
      // each run is one loop (a loop a cell, of about two grains each, made the list build
      // 1.5x as slow: docs/performance.md). Column c + wraps nx is column c seen wraps Lx on.
      const int wraps = (c_lo >= 0 ? c_lo / nx : -((nx - 1 - c_lo) / nx));  // floor(c_lo / nx)
      c_lo -= wraps * nx;
      c_hi -= wraps * nx;
      const double ox = wraps * box.lx() - x_offset;
      const std::size_t first = static_cast<std::size_t>(row) * static_cast<std::size_t>(nx);
      if (c_hi < nx) {
        at = scan_cells(i, ox, oy, first + static_cast<std::size_t>(c_lo), first + static_cast<std::size_t>(c_hi),
                        out, at);
      } else {
        at = scan_cells(i, ox, oy, first + static_cast<std::size_t>(c_lo), first + static_cast<std::size_t>(nx - 1),
                        out, at);
        at = scan_cells(i, ox + box.lx(), oy, first, first + static_cast<std::size_t>(c_hi - nx), out, at);
      }
    }
    return at;
  };
  // the candidates grain i can meet: its 3 rows' runs of cells
  auto candidates = [&](std::size_t i) {
    const int cy = static_cast<int>(cell_of[i]) / nx;
    std::size_t c = 0;
    for (int dyc = -1; dyc <= 1; ++dyc) {
      int row = cy + dyc;
      row += row < 0 ? ny : (row >= ny ? -ny : 0);  // periodic in y, without a modulo's integer division
      const std::size_t first = static_cast<std::size_t>(row) * static_cast<std::size_t>(nx);
      c += cell_start[first + static_cast<std::size_t>(nx)] - cell_start[first];  // a bound: the whole row
    }
    return c;
  };
  // Each thread appends the partners of its block of owners to its own vector, each row sorted,
  // so the blocks laid end to end in thread order are the rows in owner order.
  count_.assign(n, 0);
  blocks_.resize(static_cast<std::size_t>(std::max(threads, 1)));
  for (auto& b : blocks_) b.clear();  // here, not in the region: a smaller team leaves some unvisited
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::uint32_t>& out = blocks_[static_cast<std::size_t>(omp_get_thread_num())];
    const Block mine = this_thread_block(n);
    std::size_t at = 0;
    for (std::size_t i = mine.lo; i < mine.hi; ++i) {
      // room for every candidate, grown by doubling (a resize a grain zero-filled every time)
      const std::size_t need = at + candidates(i);
      if (out.size() < need) out.resize(std::max(need, 2 * out.size()));
      const std::size_t first = at;
      at = scan_partners(i, out.data(), at);
      std::sort(out.begin() + static_cast<long>(first), out.begin() + static_cast<long>(at));
      count_[i] = static_cast<std::uint32_t>(at - first);
    }
    out.resize(at);
  }
  finish_rows(count_, blocks_, threads);
}

}  // namespace grainflow
