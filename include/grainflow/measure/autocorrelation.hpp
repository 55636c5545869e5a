#pragma once
// Velocity autocorrelation psi(t) = <v(t0) v(t0 + t)> / <v(t0)^2>, averaged over all grains
// and over time origins t0 taken every `origin_every` samples, for lags 0 .. max_lag samples
// of a uniformly sampled series. The same origins and groups give the mean square displacement
// <(Y(t0 + t) - Y(t0))^2> of a trajectory Y (Pairing::SquaredDifference). Work per sample: (active origins) x (grains).
// Origins are kept in groups of `group_size`, so that the steady-state part can be selected afterwards and the scatter
// between groups gives an error bar.
//
// Samples are paired with the open origins kBlock at a time, in one pass over the grains: each
// origin's values are read once a block instead of once a sample, and the block's samples are
// independent chains of adds (vector lanes). The sums are bit for bit those of one sample at a
// time, and every read (psi, lag_sums, state) includes the samples still waiting for their block.
#include <cstddef>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "grainflow/core/parallel.hpp"

namespace grainflow {

class Autocorrelation {
 public:
  // what a sample at lag L adds to its origin's sum at L: v(t0) v(t0 + L), or (v(t0 + L) - v(t0))^2
  enum class Pairing { Product, SquaredDifference };
  // samples paired in one pass over the grains (BM_PsiSample in bench/bench_kernels.cpp)
  static constexpr std::size_t kBlock = 8;
  Autocorrelation(std::size_t grains, std::size_t max_lag, std::size_t origin_every, std::size_t group_size,
                  Pairing pairing = Pairing::Product);

  // one sample of all grains' velocities, indexed by grain id; samples are dt_sample apart. The
  // dot products run on `threads` threads in fixed chunks of grains, added in chunk order: the
  // same bits on any number of threads (core/parallel.hpp)
  void add(const std::vector<double>& v, int threads = 1);

  std::size_t samples() const { return samples_; }
  std::size_t max_lag() const { return max_lag_; }
  std::size_t groups() const { return groups_.size(); }
  // sample index of the first origin of group g
  std::size_t group_start(std::size_t g) const { return g * group_size_ * origin_every_; }

  // psi over lags 0 .. max_lag from the groups [first, last): sum of C(L) / sum of C(0),
  // using only lags that every contributing origin has completed
  std::vector<double> psi(std::size_t first_group, std::size_t last_group) const;
  // the mean over grains and origins of the groups [first, last) at each lag, unnormalised (the
  // mean square displacement for Pairing::SquaredDifference), for the lags they all completed
  std::vector<double> lag_means(std::size_t first_group, std::size_t last_group) const;
  // the sums behind both: over grains and origins of the groups [first, last), and the origins, at each lag
  struct LagSums {
    std::vector<double> c, count;
  };
  LagSums lag_sums(std::size_t first_group, std::size_t last_group) const;
  // psi from such sums (psi() of the groups they hold): each lag over its own origins' mean, over
  // lag 0's, for the lags reached; empty where lag 0 holds nothing
  static std::vector<double> psi_of(const LagSums& s);
  std::size_t grains() const { return n_; }

  nlohmann::json state() const;
  void restore(const nlohmann::json& j);  // onto an object made with the same sizes

 private:
  struct Origin {
    std::size_t sample;
    std::vector<double> v;
  };
  struct Group {
    std::vector<double> c;      // sum over origins and grains of v(t0) v(t0 + L)
    std::vector<double> count;  // origins that reached lag L
  };
  // The pending samples' pairings with the open origins over all grains: products[o * kBlock + b]
  // for origin o of active_ and pending sample b (lanes of pairs that do not exist included).
  const std::vector<double>& pending_products(ChunkSums& scratch, int threads) const;
  // Adds those products to the groups, group_at(g) giving group g (this object's own or copies),
  // in the order one sample at a time would have: by sample, then by origin.
  template <class GroupAt>
  void add_pending(const std::vector<double>& products, GroupAt&& group_at) const;
  // copies of the groups in [first, last) that the pending samples add to, with their pairs added
  std::map<std::size_t, Group> groups_with_pending(std::size_t first, std::size_t last) const;
  // group g: its copy in `completed` if it has one, else this object's own
  const Group& own_or_completed(const std::map<std::size_t, Group>& completed, std::size_t g) const;
  std::size_t first_pending_sample() const { return samples_ - pending_count_; }

  std::size_t n_, max_lag_, origin_every_, group_size_;
  Pairing pairing_;
  std::size_t samples_ = 0;  // every sample added, the pending ones included
  std::deque<Origin> active_;
  std::vector<Group> groups_;
  std::vector<double> pending_;  // room for kBlock samples not yet paired, by grain: pending_[i * kBlock + b]
  std::size_t pending_count_ = 0;
  ChunkSums sums_;
};

// Persistence time Psi = integral of psi over [0, c Psi], solved by fixed-point iteration
// from the integral up to the first zero crossing (or the last lag). psi is given at lags
// k * dt; the integral is the trapezoid rule. Returns the window's Psi and whether it
// converged inside the lags available.
struct PersistenceTime {
  double psi_time = 0.0;         // Psi [time]
  double first_zero_time = 0.0;  // integral up to the first zero crossing
  double window = 0.0;           // c Psi: where the integral was cut
  bool converged = false;
  bool window_within_data = false;  // c Psi <= the longest lag
};
PersistenceTime persistence_time(const std::vector<double>& psi, double dt, double c = 5.0);

}  // namespace grainflow
