#include "grainflow/state/contact_history.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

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
                           const std::vector<double>& xi, const std::vector<double>& roll) {
  struct Entry {
    std::uint32_t i, j;
    double xi, roll;
  };
  if (!roll.empty() && roll.size() != xi.size()) throw std::out_of_range("contact history: rolling springs' count");
  std::vector<Entry> e(pi.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (pi[k] >= n || pj[k] >= n || pi[k] == pj[k]) throw std::out_of_range("contact history: bad pair index");
    // the rolling spring changes sign with the pair's order (R* (omega_i - omega_j))
    const double r = roll.empty() ? 0.0 : (pi[k] < pj[k] ? roll[k] : -roll[k]);
    e[k] = {std::min(pi[k], pj[k]), std::max(pi[k], pj[k]), xi[k], r};
  }
  std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  KeyedHistory out;
  out.rows.assign(n + 1, 0);
  out.cols.resize(e.size());
  out.history.xi.resize(e.size());
  out.history.roll.resize(roll.empty() ? 0 : e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    ++out.rows[e[k].i + 1];
    out.cols[k] = e[k].j;
    out.history.xi[k] = e[k].xi;
    if (!roll.empty()) out.history.roll[k] = e[k].roll;
  }
  for (std::size_t i = 0; i < n; ++i) out.rows[i + 1] += out.rows[i];
  return out;
}

}  // namespace grainflow
