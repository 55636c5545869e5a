#pragma once
// The contact forces: delta f = RMS of the transverse force f_y over every force-bearing contact
// (F = delta f / (P d), the paper's eq. 3), the PDF of |f_y| and its exponential tail beta,
// with the fits the text leaves open (docs/reproduction.md).
#include "grainflow/measure/histogram.hpp"
#include "grainflow/run/measurement_part.hpp"
#include "grainflow/run/measurement_plan.hpp"

namespace grainflow {

// f_y [P d] of every force-bearing contact (counted once: the pair's action; its reaction is -f_y)
std::vector<double> contact_forces_y(const Simulation& sim);

class ContactForces : public MeasurementPart {
 public:
  ContactForces(const Simulation& sim, const MeasurementPlan& plan);
  const char* name() const override { return "contact_forces"; }
  std::int64_t cadence() const override { return plan_.steps_per_sample; }
  bool reads_pair_forces() const override { return true; }
  void sample(const Simulation& sim) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& j) override;
  void report(const SteadyWindow& window, nlohmann::json& record) const override;
  NamedSeries series() const override;

 private:
  MeasurementPlan plan_;
  double P_;
  double modelled_delta_f_;  // P d (1 + 2.5 K^-1/4 I^3/4), the paper's eq. 3, for beta's rescaling
  std::vector<double> F_, F_abs_, mean_abs_fy_;
  std::vector<FineHistogram> chunks_;  // |f_y| of each chunk of plan_.samples_per_chunk samples
};

}  // namespace grainflow
