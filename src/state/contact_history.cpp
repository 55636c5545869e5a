#include "grainflow/state/contact_history.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

namespace grainflow {

void ContactHistory::carry_over(const std::vector<std::uint32_t>& old_rows, const std::vector<std::uint32_t>& old_cols,
                                const std::vector<std::uint32_t>& new_rows,
                                const std::vector<std::uint32_t>& new_cols) {
  std::vector<double> next(new_cols.size(), 0.0);
  const std::size_t n_rows = new_rows.empty() ? 0 : new_rows.size() - 1;
  const bool have_old = !old_rows.empty() && xi.size() == old_cols.size();
  if (have_old) {
    // both rows are sorted by partner: a merge walk finds the surviving pairs
    for (std::size_t i = 0; i < n_rows && i + 1 < old_rows.size(); ++i) {
      std::uint32_t a = old_rows[i];
      const std::uint32_t a_end = old_rows[i + 1];
      for (std::uint32_t b = new_rows[i]; b < new_rows[i + 1]; ++b) {
        while (a < a_end && old_cols[a] < new_cols[b]) ++a;
        if (a < a_end && old_cols[a] == new_cols[b]) next[b] = xi[a];
      }
    }
  }
  xi.swap(next);
}

KeyedHistory keyed_history(std::size_t n, const std::vector<std::uint32_t>& pi, const std::vector<std::uint32_t>& pj,
                           const std::vector<double>& xi) {
  struct Entry {
    std::uint32_t i, j;
    double xi;
  };
  std::vector<Entry> e(pi.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (pi[k] >= n || pj[k] >= n || pi[k] == pj[k]) throw std::out_of_range("contact history: bad pair index");
    e[k] = {std::min(pi[k], pj[k]), std::max(pi[k], pj[k]), xi[k]};
  }
  std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  KeyedHistory out;
  out.rows.assign(n + 1, 0);
  out.cols.resize(e.size());
  out.history.xi.resize(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    ++out.rows[e[k].i + 1];
    out.cols[k] = e[k].j;
    out.history.xi[k] = e[k].xi;
  }
  for (std::size_t i = 0; i < n; ++i) out.rows[i + 1] += out.rows[i];
  return out;
}

}  // namespace grainflow
