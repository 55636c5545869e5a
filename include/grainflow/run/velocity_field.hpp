#pragma once
// The structure of the non-affine velocity field u = v - gammadot (y - Ly/2) e_x (issue 33):
// its correlations C_yy along x and C_xx along y, a vortex size read from C_yy, and its energy
// spectrum E(k) on the cell's own wave vectors with the share in the longest wavelengths the
// cell holds (measure/velocity_field.hpp; docs/model.md section 16). Sampled every 4th force
// sample, kept per group of 8 samples for the delete-one-group jackknife.
#include "grainflow/measure/velocity_field.hpp"
#include "grainflow/run/measurement_part.hpp"
#include "grainflow/run/measurement_plan.hpp"

namespace grainflow {

class VelocityField : public LateStartingPart {
 public:
  static constexpr std::int64_t kEveryForceSamples = 4;
  static constexpr std::size_t kGroupSamples = 8;
  VelocityField(const Simulation& sim, const MeasurementPlan& plan);
  const char* name() const override { return "velocity_field"; }
  std::int64_t cadence() const override { return kEveryForceSamples * steps_per_sample_; }
  void sample(const Simulation& sim) override;
  void start_late(std::int64_t steps_seen) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& j) override;
  void report(const SteadyWindow& window, nlohmann::json& record) const override;

 private:
  struct Group {
    std::int64_t first_step = 0;  // of its first sample
    std::size_t samples = 0;
    std::vector<double> cyy_x, cyy_x_count, cxx_y, cxx_y_count, energy;
  };
  Group sum_of(const std::vector<const Group*>& groups) const;
  struct Readings {
    std::vector<double> cyy, cxx;  // normalised by their value at lag 0
    double ell, zero, long_wave_share, long_wave_slope;
    bool at_half_width;  // the lowest point of C_yy is the last lag
  };
  Readings read(const Group& g) const;

  std::int64_t steps_per_sample_;
  double gd_, lx_, ly0_;
  std::size_t nx_, ny_, shells_;
  std::int64_t steps_seen_ = 0;  // the measurement's step of the last sample
  std::vector<Group> groups_;
  std::vector<double> ux_, uy_;  // scratch
  FieldScratch scratch_;
};

}  // namespace grainflow
