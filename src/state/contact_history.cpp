#include "grainflow/state/contact_history.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

#include "grainflow/core/counting_sort.hpp"

namespace grainflow {

void ContactHistory::carry_over(const std::vector<std::uint32_t>& old_rows, const std::vector<std::uint32_t>& old_cols,
                                const std::vector<std::uint32_t>& new_rows,
                                const std::vector<std::uint32_t>& new_cols, int threads) {
  std::vector<double> next(new_cols.size(), 0.0);
  std::vector<double> next_roll(roll.empty() ? 0 : new_cols.size(), 0.0);
  const std::size_t n_rows = new_rows.empty() ? 0 : new_rows.size() - 1;
  const bool have_old = !old_rows.empty() && xi.size() == old_cols.size();
  const bool have_roll = !roll.empty() && roll.size() == old_cols.size();
  if (have_old) {
    // both rows are sorted by partner: a merge walk finds the surviving pairs
    const auto rows = static_cast<long long>(std::min(n_rows, old_rows.size() - 1));
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long long r = 0; r < rows; ++r) {
      const auto i = static_cast<std::size_t>(r);
      std::uint32_t a = old_rows[i];
      const std::uint32_t a_end = old_rows[i + 1];
      for (std::uint32_t b = new_rows[i]; b < new_rows[i + 1]; ++b) {
        while (a < a_end && old_cols[a] < new_cols[b]) ++a;
        if (a < a_end && old_cols[a] == new_cols[b]) {
          next[b] = xi[a];
          if (have_roll) next_roll[b] = roll[a];
        }
      }
    }
  }
  xi.swap(next);
  roll.swap(next_roll);
}

KeyedHistory keyed_history(std::size_t n, const std::vector<std::uint32_t>& pi, const std::vector<std::uint32_t>& pj,
                           const std::vector<double>& xi, const std::vector<double>& roll, int threads) {
  if (!roll.empty() && roll.size() != xi.size()) throw std::out_of_range("contact history: rolling springs' count");
  const std::size_t m = pi.size();
  std::vector<std::uint32_t> lo(m), hi(m);
  for (std::size_t k = 0; k < m; ++k) {
    if (pi[k] >= n || pj[k] >= n || pi[k] == pj[k]) throw std::out_of_range("contact history: bad pair index");
    lo[k] = std::min(pi[k], pj[k]);
    hi[k] = std::max(pi[k], pj[k]);
  }
  // the springs by row (the lower grain: a counting sort, core/counting_sort.hpp), then each
  // row by partner
  CountingSort by_row;
  by_row.sort(lo.data(), m, n, threads);
  KeyedHistory out;
  out.rows = by_row.start;
  out.cols.resize(m);
  out.history.xi.resize(m);
  out.history.roll.resize(roll.empty() ? 0 : m);
  const auto rows = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long r = 0; r < rows; ++r) {
    const auto first = by_row.order.begin() + by_row.start[r], last = by_row.order.begin() + by_row.start[r + 1];
    std::sort(first, last, [&](std::uint32_t a, std::uint32_t b) { return hi[a] < hi[b]; });
    for (auto it = first; it != last; ++it) {
      const std::size_t at = static_cast<std::size_t>(it - by_row.order.begin()), k = *it;
      out.cols[at] = hi[k];
      out.history.xi[at] = xi[k];
      // the rolling spring changes sign with the pair's order (R* (omega_i - omega_j))
      if (!roll.empty()) out.history.roll[at] = pi[k] < pj[k] ? roll[k] : -roll[k];
    }
  }
  return out;
}

}  // namespace grainflow
