#pragma once
// The readings of delta f and delta v that the paper's text leaves open (sim/definition_sample.hpp),
// normalised as F and dv: f_y counted once, |f|, f_n, and v_y about its layer's mean.
#include "grainflow/core/parallel.hpp"
#include "grainflow/run/measurement_part.hpp"
#include "grainflow/run/measurement_plan.hpp"

namespace grainflow {

class DefinitionReadings : public MeasurementPart {
 public:
  DefinitionReadings(const Simulation& sim, const MeasurementPlan& plan);
  const char* name() const override { return "definition_readings"; }
  std::int64_t cadence() const override { return steps_per_sample_; }
  bool reads_pair_forces() const override { return true; }
  void sample(const Simulation& sim) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& j) override;
  void report(const SteadyWindow& window, nlohmann::json& record) const override;
  NamedSeries series() const override;

 private:
  std::int64_t steps_per_sample_;
  double P_, gd_;
  std::vector<double> F_once_, F_magnitude_, F_normal_, dv_local_;
  ChunkSums sums_;  // scratch of a sample on the run's threads
};

}  // namespace grainflow
