#pragma once
// The flow's homogeneity (docs/model.md "Homogeneity"): the time-averaged profile of v_x over
// profile_bins layers of y/Ly, and sigma_xy in kLayerBins layers (the momentum balance), with
// the verdict of both.
#include "grainflow/measure/velocity_profile.hpp"
#include "grainflow/run/measurement_part.hpp"
#include "grainflow/run/measurement_plan.hpp"

namespace grainflow {

// The paper's laws hold for steady, homogeneous shear, so a record is homogeneous only if its
// time-averaged profile is linear with the imposed slope and its shear stress is the same in
// every layer. Thresholds: the low-I records of results/quick.json have |slope - 1| <= 0.031 and
// deviations <= 0.023; the old scheme's I = 0.5 records 0.085-0.104 and 0.017-0.019.
inline constexpr double kMaxSlopeError = 0.05;        // |slope / gammadot - 1|
inline constexpr double kMaxProfileDeviation = 0.03;  // largest bin deviation from the line / (gammadot Ly)
// a layer's sigma_xy off the mean of the layers by more than this fraction of it ...
inline constexpr double kMaxStressVariation = 0.05;
// ... and by more than this many of its standard errors is a failed momentum balance
inline constexpr double kStressVariationZ = 4.0;
inline constexpr std::size_t kLayerBins = 10;  // layers of y/Ly for the stress balance

// The verdict from the profile's slope and deviation and the layers' sigma_xy (means and
// standard errors): {"homogeneous", "reasons", the numbers and the thresholds}.
nlohmann::json homogeneity_verdict(double slope_over_gd, double max_deviation_over_gd_ly,
                                   const std::vector<double>& layer_sxy, const std::vector<double>& layer_sxy_stderr);

class ProfileLayers : public MeasurementPart {
 public:
  ProfileLayers(const Simulation& sim, const MeasurementPlan& plan);
  const char* name() const override { return "profile_layers"; }
  std::int64_t cadence() const override { return plan_.steps_per_sample; }
  bool reads_pair_forces() const override { return true; }
  void sample(const Simulation& sim) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& j) override;
  // reads the series "L_y" for the cell's mean height over the window
  void report(const SteadyWindow& window, nlohmann::json& record) const override;

 private:
  MeasurementPlan plan_;
  double gd_, P_;
  std::size_t samples_ = 0;
  std::vector<VelocityProfile> chunks_;  // of plan_.samples_per_chunk samples each
  std::vector<double> layer_sxy_;        // sigma_xy / P of each layer at each sample, kLayerBins a sample
  ChunkSums sums_;                       // scratch of a sample on the run's threads
};

}  // namespace grainflow
