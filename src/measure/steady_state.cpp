#include "grainflow/measure/steady_state.hpp"

#include <cmath>
#include <limits>

#include "grainflow/measure/mean_error.hpp"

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

HalfComparison compare_halves(const std::vector<double>& s, std::size_t start) {
  HalfComparison c;
  if (start >= s.size() || s.size() - start < 32) return c;  // too short to tell (16 per half)
  const std::size_t half = (s.size() - start) / 2;
  const MeanError a = mean_error(std::vector<double>(s.begin() + start, s.begin() + start + half));
  const MeanError b = mean_error(std::vector<double>(s.begin() + start + half, s.begin() + start + 2 * half));
  c.first = a.mean;
  c.second = b.mean;
  const double se = std::hypot(a.stderr_, b.stderr_);
  c.z = se > 0.0 ? std::abs(b.mean - a.mean) / se : (a.mean == b.mean ? 0.0 : INFINITY);
  return c;
}

}  // namespace grainflow
