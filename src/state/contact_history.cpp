#include "grainflow/state/contact_history.hpp"

#include <cstddef>

namespace grainflow {

void ContactHistory::carry_over(const std::vector<std::uint32_t>& old_rows,
                                const std::vector<std::uint32_t>& old_cols,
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

}  // namespace grainflow
