#pragma once
// The velocity persistence: psi(t), the autocorrelation of the grains' v_y followed grain by
// grain, and the persistence time Psi (the paper's eq. 5), sampled at a finer interval of its
// own (plan.steps_per_psi_sample) and kept per group of origins, so that the groups that start
// before the steady window can be dropped.
#include "grainflow/measure/autocorrelation.hpp"
#include "grainflow/measure/spectral_peak.hpp"
#include "grainflow/run/measurement_part.hpp"
#include "grainflow/run/measurement_plan.hpp"

namespace grainflow {

// a spectral peak of psi below this share of psi(0) is not reported: at I = 0.1 the strongest
// local maxima held 1e-4 to 6e-4 (the spectrum's noise), the cell's lowest shear wave at
// 4x10^4 grains 0.18 to 0.62 (results/size-study/README.md)
inline constexpr double kRingingPeakWeight = 0.01;

// psi's oscillations (measure/spectral_peak.hpp) of weight at least kRingingPeakWeight, the
// strongest first, with periods from 4 lags (resolved) to half the longest lag (two periods
// inside the data): at low I the cell's standing shear waves ring in psi (run/cell_ringing.hpp,
// docs/model.md section 16)
std::vector<SpectralPeak> psi_oscillations(const std::vector<double>& psi, double dt);

// a peak is "significant" when its weight is this many of its errors above zero
inline constexpr double kSignificantRinging = 3.0;

// {"found", "significant", "period", "period_stderr", "weight", "weight_stderr", "band",
//  "weight_all_peaks", "weight_all_peaks_stderr", "peaks", "method"} of psi over its groups
// [first, end): the strongest peak, and the weights of all summed; the errors by the
// delete-one-group jackknife, each replicate reading every peak again inside the whole's band
// (oscillation_near); "found": false where psi has none
nlohmann::json psi_ringing(const Autocorrelation& psi, std::size_t first_group, double dt);

class Persistence : public MeasurementPart {
 public:
  Persistence(const Simulation& sim, const MeasurementPlan& plan);
  const char* name() const override { return "persistence"; }
  std::int64_t cadence() const override { return plan_.steps_per_psi_sample; }
  void sample(const Simulation& sim) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& j) override;
  void report(const SteadyWindow& window, nlohmann::json& record) const override;

 private:
  // the first group of origins that starts in the steady window
  std::size_t first_group(const SteadyWindow& window) const;

  MeasurementPlan plan_;
  double gd_, dt_of_step_;
  Autocorrelation psi_;
  std::vector<double> vy_by_id_;
};

}  // namespace grainflow
