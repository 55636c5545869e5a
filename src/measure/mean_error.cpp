#include "grainflow/measure/mean_error.hpp"

#include <algorithm>
#include <cmath>

namespace grainflow {

namespace {
// autocovariance at lag t about the series mean, over the n - t available products
double autocovariance(const std::vector<double>& x, double mean, std::size_t t) {
  double s = 0.0;
  for (std::size_t k = 0; k + t < x.size(); ++k) s += (x[k] - mean) * (x[k + t] - mean);
  return s / static_cast<double>(x.size() - t);
}
}  // namespace

MeanError mean_error(const std::vector<double>& series) {
  MeanError out;
  const std::size_t n = series.size();
  out.samples = n;
  if (n == 0) return out;
  double mean = 0.0;
  for (double v : series) mean += v;
  mean /= static_cast<double>(n);
  out.mean = mean;
  if (n < 2) return out;
  const double g0 = autocovariance(series, mean, 0);
  if (!(g0 > 0.0)) {  // a constant series: no error
    out.n_effective = static_cast<double>(n);
    out.reliable = static_cast<double>(n) >= kMinReliableSamples;
    return out;
  }

  // Geyer's initial monotone sequence: the sums of neighbouring autocovariances
  // G_k = g(2k) + g(2k+1) are positive and decreasing for a reversible stationary process; sum
  // them while the estimates stay positive, each capped at the one before (lags up to n/2)
  double integrated = -g0;  // g0 + 2 sum_{t>=1} g(t) = -g0 + 2 sum_k G_k
  double previous = INFINITY;
  std::size_t k = 0;
  bool ended = false;
  for (; 2 * k + 1 <= n / 2; ++k) {
    const double pair = (k == 0 ? g0 : autocovariance(series, mean, 2 * k)) + autocovariance(series, mean, 2 * k + 1);
    if (!(pair > 0.0)) {
      ended = true;
      break;
    }
    previous = std::min(previous, pair);
    integrated += 2.0 * previous;
  }
  const std::size_t window = k > 0 ? 2 * k - 1 : 0;
  // subtracting the sample mean lowers every g(t) by about var(mean) = C/n; adding it back to
  // the 2W + 1 terms summed gives C (1 + (2W + 1)/n) (Wolff 2004, eq. 49)
  integrated = std::max(integrated, g0) * (1.0 + static_cast<double>(2 * window + 1) / static_cast<double>(n));
  out.window = window;
  out.stderr_ = std::sqrt(integrated / static_cast<double>(n));
  out.tau_int = 0.5 * integrated / g0;
  out.n_effective = static_cast<double>(n) / (2.0 * out.tau_int);
  out.reliable = ended && out.n_effective >= kMinReliableSamples;
  return out;
}

MeanError correlated_jackknife(double estimate, const std::vector<double>& leave_one_out) {
  const double g = static_cast<double>(leave_one_out.size());
  std::vector<double> pseudo;
  pseudo.reserve(leave_one_out.size());
  for (double t : leave_one_out) pseudo.push_back(g * estimate - (g - 1.0) * t);
  return mean_error(pseudo);
}

}  // namespace grainflow
