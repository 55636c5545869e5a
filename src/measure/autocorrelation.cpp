#include "grainflow/measure/autocorrelation.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace grainflow {

Autocorrelation::Autocorrelation(std::size_t grains, std::size_t max_lag, std::size_t origin_every,
                                 std::size_t group_size, Pairing pairing)
    : n_(grains),
      max_lag_(max_lag),
      origin_every_(std::max<std::size_t>(1, origin_every)),
      group_size_(std::max<std::size_t>(1, group_size)),
      pairing_(pairing),
      pending_(grains * kBlock, 0.0) {}

void Autocorrelation::add(const std::vector<double>& v, int threads) {
  if (samples_ % origin_every_ == 0) {
    const std::size_t g = samples_ / origin_every_ / group_size_;
    if (g >= groups_.size())
      groups_.push_back({std::vector<double>(max_lag_ + 1, 0.0), std::vector<double>(max_lag_ + 1, 0.0)});
    active_.push_back({samples_, v});
  }
  for (std::size_t i = 0; i < n_; ++i) pending_[i * kBlock + pending_count_] = v[i];
  ++pending_count_;
  ++samples_;
  if (pending_count_ < kBlock) return;
  add_pending(pending_products(sums_, threads), [&](std::size_t g) -> Group& { return groups_[g]; });
  while (!active_.empty() && samples_ - 1 - active_.front().sample >= max_lag_) active_.pop_front();
  pending_count_ = 0;
}

const std::vector<double>& Autocorrelation::pending_products(ChunkSums& scratch, int threads) const {
  std::vector<const double*> open;
  for (const Origin& o : active_) open.push_back(o.v.data());
  const std::size_t m = open.size();
  const double* w = pending_.data();
  const double* const* a = open.data();
  const bool squared = pairing_ == Pairing::SquaredDifference;
  constexpr std::size_t B = kBlock;
  // Over a chunk of grains, four origins a pass: each origin's value is paired with the block's
  // B samples, contiguous for the grain (a vector multiply and add), so 4 x B chains of adds overlap; one
  // chain an origin had waited on the add's latency (docs/performance.md). Each lane is the plain
  // sum over the chunk's grains in order, whatever the block: the bits of one sample at a time.
  return chunked_sums(n_, kGrainChunk, m * B, threads, scratch, [&](std::size_t lo, std::size_t hi, double* out) {
    std::size_t o = 0;
    for (; o + 4 <= m; o += 4) {
      double s[4][B] = {};
      const double *a0 = a[o], *a1 = a[o + 1], *a2 = a[o + 2], *a3 = a[o + 3];
      for (std::size_t i = lo; i < hi; ++i) {
        const double* wi = w + i * B;
        const double x0 = a0[i], x1 = a1[i], x2 = a2[i], x3 = a3[i];
        if (squared) {
          for (std::size_t b = 0; b < B; ++b) {
            const double d0 = wi[b] - x0, d1 = wi[b] - x1, d2 = wi[b] - x2, d3 = wi[b] - x3;
            s[0][b] += d0 * d0, s[1][b] += d1 * d1, s[2][b] += d2 * d2, s[3][b] += d3 * d3;
          }
        } else {
          for (std::size_t b = 0; b < B; ++b)
            s[0][b] += x0 * wi[b], s[1][b] += x1 * wi[b], s[2][b] += x2 * wi[b], s[3][b] += x3 * wi[b];
        }
      }
      for (std::size_t k = 0; k < 4; ++k)
        for (std::size_t b = 0; b < B; ++b) out[(o + k) * B + b] = s[k][b];
    }
    for (; o < m; ++o) {
      double s[B] = {};
      for (std::size_t i = lo; i < hi; ++i) {
        const double* wi = w + i * B;
        const double x = a[o][i];
        if (squared) {
          for (std::size_t b = 0; b < B; ++b) s[b] += (wi[b] - x) * (wi[b] - x);
        } else {
          for (std::size_t b = 0; b < B; ++b) s[b] += x * wi[b];
        }
      }
      for (std::size_t b = 0; b < B; ++b) out[o * B + b] = s[b];
    }
  });
}

template <class GroupAt>
void Autocorrelation::add_pending(const std::vector<double>& products, GroupAt&& group_at) const {
  const std::size_t s0 = first_pending_sample();
  for (std::size_t b = 0; b < pending_count_; ++b) {
    const std::size_t s = s0 + b;
    for (std::size_t o = 0; o < active_.size(); ++o) {
      const Origin& org = active_[o];
      // the pairs one sample at a time would have made: origins open at s, up to max_lag
      if (org.sample > s || s - org.sample > max_lag_) continue;
      Group& grp = group_at(org.sample / origin_every_ / group_size_);
      grp.c[s - org.sample] += products[o * kBlock + b];
      grp.count[s - org.sample] += 1.0;
    }
  }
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

std::map<std::size_t, Autocorrelation::Group> Autocorrelation::groups_with_pending(std::size_t first,
                                                                                 std::size_t last) const {
  std::map<std::size_t, Group> completed;
  const bool pending_in_range = pending_count_ > 0 && std::any_of(active_.begin(), active_.end(), [&](const Origin& o) {
    const std::size_t g = o.sample / origin_every_ / group_size_;
    return g >= first && g < last;
  });
  if (!pending_in_range) return completed;
  ChunkSums scratch;
  add_pending(pending_products(scratch, 1),
              [&](std::size_t g) -> Group& { return completed.try_emplace(g, groups_[g]).first->second; });
  return completed;
}

const Autocorrelation::Group& Autocorrelation::own_or_completed(const std::map<std::size_t, Group>& completed,
                                                                std::size_t g) const {
  const auto it = completed.find(g);
  return it != completed.end() ? it->second : groups_[g];
}

Autocorrelation::LagSums Autocorrelation::lag_sums(std::size_t first, std::size_t last) const {
  last = std::min(last, groups_.size());
  const std::map<std::size_t, Group> completed = groups_with_pending(first, last);
  LagSums s{std::vector<double>(max_lag_ + 1, 0.0), std::vector<double>(max_lag_ + 1, 0.0)};
  for (std::size_t g = first; g < last; ++g) {
    const Group& grp = own_or_completed(completed, g);
    for (std::size_t l = 0; l <= max_lag_; ++l) {
      s.c[l] += grp.c[l];
      s.count[l] += grp.count[l];
    }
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
  // the pending samples paired into the groups now, as their block would have: a pending sample
  // is needed later only as an origin, and the origins hold their own copy, so the state stays
  // the groups and the open origins, and resumes to the same bits
  const std::map<std::size_t, Group> completed = groups_with_pending(0, groups_.size());
  nlohmann::json j = {{"samples", samples_}, {"active", nlohmann::json::array()}, {"groups", nlohmann::json::array()}};
  // (not the origins whose last lag passed inside the pending block: nothing pairs with them again)
  for (const Origin& o : active_)
    if (samples_ - o.sample <= max_lag_) j["active"].push_back({{"sample", o.sample}, {"v", o.v}});
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const Group& grp = own_or_completed(completed, g);
    j["groups"].push_back({{"c", grp.c}, {"count", grp.count}});
  }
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
  pending_count_ = 0;  // state() paired them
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
