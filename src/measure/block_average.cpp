#include "grainflow/measure/block_average.hpp"

#include <cmath>

namespace grainflow {

namespace {
struct Level {
  double se, se_error;
};

Level naive_error(const std::vector<double>& s) {
  const double n = static_cast<double>(s.size());
  double mean = 0.0;
  for (double v : s) mean += v;
  mean /= n;
  double var = 0.0;
  for (double v : s) var += (v - mean) * (v - mean);
  var /= (n - 1.0);
  const double se = std::sqrt(var / n);
  return {se, se / std::sqrt(2.0 * (n - 1.0))};
}
}  // namespace

BlockEstimate block_average(const std::vector<double>& series) {
  BlockEstimate out;
  out.samples = series.size();
  if (series.empty()) return out;
  double mean = 0.0;
  for (double v : series) mean += v;
  mean /= static_cast<double>(series.size());
  out.mean = mean;
  if (series.size() < 2) return out;

  std::vector<Level> levels;
  std::vector<double> s = series;
  while (s.size() >= 8) {
    levels.push_back(naive_error(s));
    std::vector<double> next(s.size() / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (s[2 * k] + s[2 * k + 1]);
    s.swap(next);
  }
  if (levels.empty()) levels.push_back(naive_error(series));

  // plateau: the first level that no later level exceeds beyond its own error bar
  std::size_t chosen = levels.size() - 1;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    bool plateau = true;
    for (std::size_t m = l + 1; m < levels.size(); ++m)
      if (levels[m].se - levels[m].se_error > levels[l].se) plateau = false;
    if (plateau) {
      chosen = l;
      break;
    }
  }
  out.level = static_cast<int>(chosen);
  out.stderr_ = levels[chosen].se;
  const double var0 = levels[0].se * levels[0].se * static_cast<double>(series.size());
  out.n_effective = out.stderr_ > 0.0 ? var0 / (out.stderr_ * out.stderr_) : static_cast<double>(series.size());
  return out;
}

}  // namespace grainflow
