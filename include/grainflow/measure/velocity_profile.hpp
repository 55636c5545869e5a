#pragma once
// Time-averaged mean velocity profile <v_x>(y) in bins of the reduced height y/Ly, and its
// least-squares slope: in steady homogeneous shear it is linear with slope gammadot.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

#include "grainflow/core/parallel.hpp"
#include "grainflow/state/particles.hpp"

namespace grainflow {

class VelocityProfile {
 public:
  explicit VelocityProfile(std::size_t bins = 10) : sum_(bins, 0.0), count_(bins, 0.0) {}

  // adds one state's grains; on `threads` threads with `scratch` for the chunk sums (the same
  // bits on any number of threads: core/parallel.hpp)
  void accumulate(const Particles& p, double ly, int threads, ChunkSums& scratch);
  void accumulate(const Particles& p, double ly) {
    ChunkSums scratch;
    accumulate(p, ly, 1, scratch);
  }
  void merge(const VelocityProfile& other);  // same number of bins
  std::size_t bins() const { return sum_.size(); }
  std::vector<double> mean_vx() const;
  // bin centres in absolute height, for a cell of mean height ly
  std::vector<double> centres(double ly) const;
  // slope d<v_x>/dy of the least-squares line through the bin means, for mean height ly
  double slope(double ly) const;
  // largest deviation of a bin mean from that line [d/t_i]
  double max_deviation(double ly) const;

  nlohmann::json state() const { return {{"sum", sum_}, {"count", count_}}; }
  static VelocityProfile from_state(const nlohmann::json& j) {
    VelocityProfile v(j.at("sum").size());
    v.sum_ = j.at("sum").get<std::vector<double>>();
    v.count_ = j.at("count").get<std::vector<double>>();
    return v;
  }

 private:
  std::vector<double> sum_, count_;
};

}  // namespace grainflow
