#include "grainflow/measure/autocorrelation.hpp"

#include <algorithm>
#include <cmath>

namespace grainflow {

Autocorrelation::Autocorrelation(std::size_t grains, std::size_t max_lag, std::size_t origin_every,
                                 std::size_t group_size, Pairing pairing)
    : n_(grains),
      max_lag_(max_lag),
      origin_every_(std::max<std::size_t>(1, origin_every)),
      group_size_(std::max<std::size_t>(1, group_size)),
      pairing_(pairing) {}

void Autocorrelation::add(const std::vector<double>& v, int threads) {
  if (samples_ % origin_every_ == 0) {
    const std::size_t g = samples_ / origin_every_ / group_size_;
    if (g >= groups_.size())
      groups_.push_back({std::vector<double>(max_lag_ + 1, 0.0), std::vector<double>(max_lag_ + 1, 0.0)});
    active_.push_back({samples_, v});
  }
  open_.clear();
  for (const Origin& o : active_) open_.push_back(o.v.data());
  const std::size_t m = open_.size();
  const double* w = v.data();
  const double* const* a = open_.data();
  const bool squared = pairing_ == Pairing::SquaredDifference;
  // Each open origin's dot product with this sample over a chunk of grains, four origins a pass:
  // four chains of adds overlap, where one chain of dependent adds an origin waited on the add's
  // latency (at (0.9, 1e-3) that was 111-119 us a step: docs/performance.md).
  const std::vector<double>& dot =
      chunked_sums(n_, kGrainChunk, m, threads, sums_, [&](std::size_t lo, std::size_t hi, double* out) {
        std::size_t o = 0;
        if (squared) {
          for (; o < m; ++o) {
            double s = 0.0;
            for (std::size_t i = lo; i < hi; ++i) s += (w[i] - a[o][i]) * (w[i] - a[o][i]);
            out[o] = s;
          }
          return;
        }
        for (; o + 4 <= m; o += 4) {
          const double *a0 = a[o], *a1 = a[o + 1], *a2 = a[o + 2], *a3 = a[o + 3];
          double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
          for (std::size_t i = lo; i < hi; ++i) {
            s0 += a0[i] * w[i];
            s1 += a1[i] * w[i];
            s2 += a2[i] * w[i];
            s3 += a3[i] * w[i];
          }
          out[o] = s0, out[o + 1] = s1, out[o + 2] = s2, out[o + 3] = s3;
        }
        for (; o < m; ++o) {
          double s = 0.0;
          for (std::size_t i = lo; i < hi; ++i) s += a[o][i] * w[i];
          out[o] = s;
        }
      });
  for (std::size_t o = 0; o < m; ++o) {
    const Origin& org = active_[o];
    Group& grp = groups_[org.sample / origin_every_ / group_size_];
    grp.c[samples_ - org.sample] += dot[o];
    grp.count[samples_ - org.sample] += 1.0;
  }
  while (!active_.empty() && samples_ - active_.front().sample >= max_lag_) active_.pop_front();
  ++samples_;
}

std::vector<double> Autocorrelation::psi(std::size_t first, std::size_t last) const {
  return psi_of(lag_sums(first, last));
}

std::vector<double> Autocorrelation::psi_of(const LagSums& s) {
  std::vector<double> out;
  if (s.count.empty() || s.count[0] == 0.0 || s.c[0] == 0.0) return out;
  // normalise each lag by its own origins' mean, so lags reached by fewer origins are unbiased
  const double c0 = s.c[0] / s.count[0];
  for (std::size_t l = 0; l < s.c.size() && s.count[l] > 0.0; ++l) out.push_back(s.c[l] / s.count[l] / c0);
  return out;
}

Autocorrelation::LagSums Autocorrelation::lag_sums(std::size_t first, std::size_t last) const {
  last = std::min(last, groups_.size());
  LagSums s{std::vector<double>(max_lag_ + 1, 0.0), std::vector<double>(max_lag_ + 1, 0.0)};
  for (std::size_t g = first; g < last; ++g)
    for (std::size_t l = 0; l <= max_lag_; ++l) {
      s.c[l] += groups_[g].c[l];
      s.count[l] += groups_[g].count[l];
    }
  return s;
}

std::vector<double> Autocorrelation::lag_means(std::size_t first, std::size_t last) const {
  const LagSums s = lag_sums(first, last);
  std::vector<double> out;
  for (std::size_t l = 0; l <= max_lag_ && s.count[l] > 0.0; ++l)
    out.push_back(s.c[l] / (s.count[l] * static_cast<double>(n_)));
  return out;
}

nlohmann::json Autocorrelation::state() const {
  nlohmann::json j = {{"samples", samples_}, {"active", nlohmann::json::array()}, {"groups", nlohmann::json::array()}};
  for (const Origin& o : active_) j["active"].push_back({{"sample", o.sample}, {"v", o.v}});
  for (const Group& g : groups_) j["groups"].push_back({{"c", g.c}, {"count", g.count}});
  return j;
}

void Autocorrelation::restore(const nlohmann::json& j) {
  samples_ = j.at("samples").get<std::size_t>();
  active_.clear();
  for (const auto& o : j.at("active"))
    active_.push_back({o.at("sample").get<std::size_t>(), o.at("v").get<std::vector<double>>()});
  groups_.clear();
  for (const auto& g : j.at("groups"))
    groups_.push_back({g.at("c").get<std::vector<double>>(), g.at("count").get<std::vector<double>>()});
}

PersistenceTime persistence_time(const std::vector<double>& psi, double dt, double c) {
  PersistenceTime out;
  if (psi.size() < 2) return out;
  // cumulative trapezoid integral at each lag
  std::vector<double> cum(psi.size(), 0.0);
  for (std::size_t k = 1; k < psi.size(); ++k) cum[k] = cum[k - 1] + 0.5 * dt * (psi[k - 1] + psi[k]);
  auto integral_to = [&](double t) {
    const double u = t / dt;
    const auto k = static_cast<std::size_t>(std::floor(u));
    if (k + 1 >= psi.size()) return cum.back();
    const double f = u - static_cast<double>(k);  // linear psi inside the interval
    const double psi_t = psi[k] + f * (psi[k + 1] - psi[k]);
    return cum[k] + 0.5 * f * dt * (psi[k] + psi_t);
  };
  std::size_t zero = psi.size() - 1;
  for (std::size_t k = 1; k < psi.size(); ++k)
    if (psi[k] <= 0.0) {
      zero = k;
      break;
    }
  out.first_zero_time = cum[zero];
  double p = out.first_zero_time;
  for (int it = 0; it < 200; ++it) {
    const double next = integral_to(c * p);
    if (std::abs(next - p) <= 1e-10 * std::max(1.0, std::abs(p))) {
      out.converged = true;
      p = next;
      break;
    }
    p = next;
  }
  out.psi_time = p;
  out.window = c * p;
  out.window_within_data = out.window <= dt * static_cast<double>(psi.size() - 1);
  return out;
}

}  // namespace grainflow
