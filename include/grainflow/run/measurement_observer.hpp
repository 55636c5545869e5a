#pragma once
// The run's measurement parts, sampled after every step.
#include "grainflow/run/measurement_set.hpp"
#include "grainflow/run/shear_loop.hpp"

namespace grainflow {

class MeasurementObserver : public StepObserver {
 public:
  explicit MeasurementObserver(MeasurementSet& set) : set_(set) {}
  std::int64_t cadence() const override { return 1; }  // each part keeps its own cadence
  void after_step(const Simulation& sim, std::int64_t, LoopStop&) override { set_.after_step(sim); }
  bool reads_pair_forces(std::int64_t) const override { return set_.next_step_reads_pair_forces(); }

 private:
  MeasurementSet& set_;
};

}  // namespace grainflow
