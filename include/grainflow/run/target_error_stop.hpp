#pragma once
// --target-error: the run stops once F, dv_over_gd, A and Psi_gd have reliable relative errors
// below their targets, checked once a strain unit from min_strain on.
#include <cmath>
#include <nlohmann/json.hpp>

#include "grainflow/run/measurement_set.hpp"
#include "grainflow/run/shear_loop.hpp"

namespace grainflow {

// Whether a run's errors meet its targets.
struct TargetCheck {
  bool met;                     // F, dv_over_gd and A within target, Psi_gd within psi_target, all reliable
  double worst_relative_error;  // the largest of the four relative errors
};

// from a record's observables; an error that cannot be trusted (too few independent samples)
// does not meet a target
TargetCheck check_targets(const nlohmann::json& observables, double target, double psi_target);

// the observables of the steady window as the record would report them now
nlohmann::json current_observables(const MeasurementSet& set, double response_strain);

class TargetErrorStop : public StepObserver {
 public:
  TargetErrorStop(const MeasurementSet& set, double response_strain, double target, double psi_target,
                  std::int64_t check_every, std::int64_t k_first)
      : set_(set),
        response_strain_(response_strain),
        target_(target),
        psi_target_(psi_target),
        every_(check_every),
        k_first_(k_first) {}
  std::int64_t cadence() const override { return every_; }
  void after_step(const Simulation& sim, std::int64_t k, LoopStop& stop) override;
  bool may_finish(std::int64_t k) const override { return k >= k_first_; }
  // the worst relative error at the last check (NaN before the first)
  double last_worst_relative_error() const { return last_worst_; }

 private:
  const MeasurementSet& set_;
  double response_strain_, target_, psi_target_;
  std::int64_t every_, k_first_;
  double last_worst_ = NAN;
};

}  // namespace grainflow
