#pragma once
// The velocity persistence: psi(t), the autocorrelation of the grains' v_y followed grain by
// grain, and the persistence time Psi (the paper's eq. 5), sampled at a finer interval of its
// own (plan.steps_per_psi_sample) and kept per group of origins, so that the groups that start
// before the steady window can be dropped.
#include "grainflow/measure/autocorrelation.hpp"
#include "grainflow/run/measurement_part.hpp"
#include "grainflow/run/measurement_plan.hpp"

namespace grainflow {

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
