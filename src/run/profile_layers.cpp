#include "grainflow/run/profile_layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "grainflow/measure/mean_error.hpp"
#include "grainflow/sim/layer_profile.hpp"
#include "grainflow/sim/measurement_threads.hpp"

namespace grainflow {

nlohmann::json homogeneity_verdict(double slope_over_gd, double max_deviation_over_gd_ly,
                                   const std::vector<double>& layer_sxy, const std::vector<double>& layer_sxy_stderr) {
  nlohmann::json reasons = nlohmann::json::array();
  char buf[200];
  if (!(std::abs(slope_over_gd - 1.0) <= kMaxSlopeError)) {
    std::snprintf(buf, sizeof buf, "profile slope %.3f x gammadot (allowed 1 +- %.2f)", slope_over_gd, kMaxSlopeError);
    reasons.push_back(buf);
  }
  if (!(max_deviation_over_gd_ly <= kMaxProfileDeviation)) {
    std::snprintf(buf, sizeof buf, "profile off its line by %.3f gammadot Ly (allowed %.2f)", max_deviation_over_gd_ly,
                  kMaxProfileDeviation);
    reasons.push_back(buf);
  }
  // the momentum balance: the layers' sigma_xy against their mean
  double mean = 0.0;
  for (double s : layer_sxy) mean += s;
  mean /= std::max<double>(1.0, static_cast<double>(layer_sxy.size()));
  double variation = 0.0, z = 0.0;
  for (std::size_t b = 0; b < layer_sxy.size(); ++b) {
    const double dev = std::abs(layer_sxy[b] - mean);
    const double rel = mean != 0.0 ? dev / std::abs(mean) : 0.0;
    const double zb = b < layer_sxy_stderr.size() && layer_sxy_stderr[b] > 0.0 ? dev / layer_sxy_stderr[b] : 0.0;
    variation = std::max(variation, rel);
    z = std::max(z, zb);
  }
  const bool balanced = layer_sxy.empty() || !(variation > kMaxStressVariation && z > kStressVariationZ);
  if (!balanced) {
    std::snprintf(buf, sizeof buf, "sigma_xy differs between layers by %.0f%% of its mean (%.1f standard errors)",
                  100.0 * variation, z);
    reasons.push_back(buf);
  }
  return {{"homogeneous", reasons.empty()},
          {"reasons", reasons},
          {"profile_slope_over_gd", slope_over_gd},
          {"max_deviation_over_gd_ly", max_deviation_over_gd_ly},
          {"sigma_xy_layer_variation", variation},
          {"sigma_xy_layer_z", z},
          {"thresholds",
           {{"slope_error", kMaxSlopeError},
            {"max_deviation_over_gd_ly", kMaxProfileDeviation},
            {"sigma_xy_layer_variation", kMaxStressVariation},
            {"sigma_xy_layer_z", kStressVariationZ}}}};
}

ProfileLayers::ProfileLayers(const Simulation& sim, const MeasurementPlan& plan)
    : plan_(plan), gd_(sim.box().shear_rate()), P_(sim.params().pressure.target) {}

void ProfileLayers::sample(const Simulation& sim) {
  const std::size_t c = samples_ / plan_.samples_per_chunk;
  if (c >= chunks_.size()) chunks_.emplace_back(plan_.profile_bins);
  chunks_[c].accumulate(sim.particles(), sim.box().ly(), measurement_threads(sim), sums_);
  ++samples_;
  // sigma_xy of kLayerBins layers (sim/layer_profile.hpp)
  const LayerProfile L = layer_profile(sim, kLayerBins, sums_);
  for (std::size_t b = 0; b < kLayerBins; ++b) layer_sxy_.push_back(L.sxy(b) / P_);
}

void ProfileLayers::report(const SteadyWindow& window, nlohmann::json& record) const {
  const std::size_t first = window.first;
  // the profile of the chunks that lie wholly in the steady state
  const std::size_t c0 = (first + plan_.samples_per_chunk - 1) / plan_.samples_per_chunk;
  const std::size_t n_kept = chunks_.size() > c0 ? chunks_.size() - c0 : 0;
  VelocityProfile all(plan_.profile_bins);
  for (std::size_t c = c0; c < chunks_.size(); ++c) all.merge(chunks_[c]);
  const std::vector<double>& ly = window.all->series("L_y");
  double ly_mean = 0.0;
  for (std::size_t k = first; k < ly.size(); ++k) ly_mean += ly[k];
  ly_mean /= std::max<double>(1.0, static_cast<double>(ly.size() - std::min(first, ly.size())));
  record["velocity_profile"] = {{"y", all.centres(ly_mean)},
                                {"vx", all.mean_vx()},
                                {"slope_over_gd", all.slope(ly_mean) / gd_},
                                {"max_deviation_over_gd_ly", all.max_deviation(ly_mean) / (gd_ * ly_mean)}};
  // the momentum balance: each layer's time-averaged sigma_xy, with its standard error (mean_error.hpp)
  std::vector<double> layer_mean, layer_err;
  const std::size_t layer_samples = layer_sxy_.size() / kLayerBins;
  for (std::size_t b = 0; b < kLayerBins && first < layer_samples; ++b) {
    std::vector<double> s;
    for (std::size_t k = first; k < layer_samples; ++k) s.push_back(layer_sxy_[k * kLayerBins + b]);
    const MeanError e = mean_error(s);
    layer_mean.push_back(e.mean);
    layer_err.push_back(e.stderr_);
  }
  record["layers"] = {{"bins", kLayerBins}, {"sigma_xy_over_P", layer_mean}, {"stderr", layer_err}};
  if (n_kept == 0)  // nothing to judge from: say so rather than judge an empty profile
    record["homogeneity"] = {
        {"homogeneous", false},
        {"reasons", {"no steady chunk of samples to measure the profile from: the run is too short"}}};
  else
    record["homogeneity"] = homogeneity_verdict(all.slope(ly_mean) / gd_, all.max_deviation(ly_mean) / (gd_ * ly_mean),
                                                layer_mean, layer_err);
}

nlohmann::json ProfileLayers::state() const {
  nlohmann::json chunks = nlohmann::json::array();
  for (const VelocityProfile& p : chunks_) chunks.push_back({{"profile", p.state()}});
  return {{"samples", samples_}, {"chunks", chunks}, {"layer_sxy", layer_sxy_}};
}

void ProfileLayers::restore(const nlohmann::json& j) {
  samples_ = j.at("samples").get<std::size_t>();
  chunks_.clear();
  for (const auto& c : j.at("chunks")) chunks_.push_back(VelocityProfile::from_state(c.at("profile")));
  layer_sxy_ = j.at("layer_sxy").get<std::vector<double>>();
}

}  // namespace grainflow
