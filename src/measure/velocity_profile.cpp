#include "grainflow/measure/velocity_profile.hpp"

#include <algorithm>
#include <cmath>

namespace grainflow {

void VelocityProfile::accumulate(const Particles& p, double ly, int threads, ChunkSums& scratch) {
  const std::size_t nb = sum_.size();
  const std::vector<double>& s =
      chunked_sums(p.size(), kGrainChunk, 2 * nb, threads, scratch, [&](std::size_t lo, std::size_t hi, double* out) {
        for (std::size_t i = lo; i < hi; ++i) {
          const auto b = std::min(nb - 1, static_cast<std::size_t>(p.y[i] / ly * static_cast<double>(nb)));
          out[b] += p.vx[i];
          out[nb + b] += 1.0;
        }
      });
  for (std::size_t b = 0; b < nb; ++b) {
    sum_[b] += s[b];
    count_[b] += s[nb + b];
  }
}

void VelocityProfile::merge(const VelocityProfile& o) {
  for (std::size_t b = 0; b < sum_.size() && b < o.sum_.size(); ++b) {
    sum_[b] += o.sum_[b];
    count_[b] += o.count_[b];
  }
}

std::vector<double> VelocityProfile::mean_vx() const {
  std::vector<double> m(sum_.size(), 0.0);
  for (std::size_t b = 0; b < m.size(); ++b) m[b] = count_[b] > 0 ? sum_[b] / count_[b] : 0.0;
  return m;
}

std::vector<double> VelocityProfile::centres(double ly) const {
  std::vector<double> c(sum_.size());
  for (std::size_t b = 0; b < c.size(); ++b) c[b] = (static_cast<double>(b) + 0.5) / static_cast<double>(c.size()) * ly;
  return c;
}

namespace {
struct Line {
  double slope, intercept;
};
Line fit(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {slope, (sy - slope * sx) / n};
}
}  // namespace

double VelocityProfile::slope(double ly) const { return fit(centres(ly), mean_vx()).slope; }

double VelocityProfile::max_deviation(double ly) const {
  const auto c = centres(ly);
  const auto m = mean_vx();
  const Line l = fit(c, m);
  double dev = 0.0;
  for (std::size_t b = 0; b < c.size(); ++b) dev = std::max(dev, std::abs(m[b] - (l.slope * c[b] + l.intercept)));
  return dev;
}

}  // namespace grainflow
