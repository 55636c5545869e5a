#pragma once
// The grains' velocity and acceleration fluctuations: delta v and delta a, the standard
// deviations of v_y and a_y = F_y / m over the grains (the mean flow is along x; the paper's
// eqs. 4 and 6), their PDFs, and the granular temperature of the non-affine motion.
#include "grainflow/measure/histogram.hpp"
#include "grainflow/run/measurement_part.hpp"
#include "grainflow/run/measurement_plan.hpp"

namespace grainflow {

class VelocitiesAccelerations : public MeasurementPart {
 public:
  VelocitiesAccelerations(const Simulation& sim, const MeasurementPlan& plan);
  const char* name() const override { return "velocities_accelerations"; }
  std::int64_t cadence() const override { return plan_.steps_per_sample; }
  void sample(const Simulation& sim) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& j) override;
  void report(const SteadyWindow& window, nlohmann::json& record) const override;
  NamedSeries series() const override;

 private:
  struct Chunk {
    FineHistogram vy, ay;
  };
  MeasurementPlan plan_;
  double gd_;
  std::vector<double> dv_, A_, T_;
  std::vector<Chunk> chunks_;  // of plan_.samples_per_chunk samples each
};

}  // namespace grainflow
