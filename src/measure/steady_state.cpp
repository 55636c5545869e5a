#include "grainflow/measure/steady_state.hpp"

#include <limits>

namespace grainflow {

std::size_t mser_truncation(const std::vector<double>& s) {
  const std::size_t n = s.size();
  if (n < 4) return 0;
  // suffix sums give every candidate's statistic in O(n)
  std::vector<double> sum(n + 1, 0.0), sum2(n + 1, 0.0);
  for (std::size_t k = n; k-- > 0;) {
    sum[k] = sum[k + 1] + s[k];
    sum2[k] = sum2[k + 1] + s[k] * s[k];
  }
  std::size_t best = 0;
  double best_stat = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d <= n / 2; ++d) {
    const double m = static_cast<double>(n - d);
    const double ss = sum2[d] - sum[d] * sum[d] / m;
    const double stat = ss / (m * m);
    if (stat < best_stat) {
      best_stat = stat;
      best = d;
    }
  }
  return best;
}

}  // namespace grainflow
