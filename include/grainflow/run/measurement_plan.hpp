#pragma once
// When and how finely a run samples what the paper measures.
#include <cstddef>
#include <cstdint>

namespace grainflow {

struct MeasurementPlan {
  std::int64_t steps_per_sample = 1;      // force / velocity / acceleration samples
  std::int64_t steps_per_psi_sample = 1;  // v_y samples for psi(t)
  std::size_t psi_max_lag = 800;          // in psi samples
  std::size_t psi_origin_every = 16;      // in psi samples
  std::size_t psi_group_size = 16;        // origins per group
  std::size_t samples_per_chunk = 10;     // force samples per histogram chunk
  double force_bin = 0.005;               // fine bin of |f_y| [P d]
  double velocity_bin = 0.001;            // fine bin of v_y [d/t_i]
  double acceleration_bin = 0.001;        // fine bin of a_y [d/t_i^2]
  std::size_t profile_bins = 10;
  double psi_window = 5.0;  // Psi = integral of psi over [0, c Psi]
  int tiles = 1;            // the packing's tiling (sim/tiled_packing.hpp): > 1 adds the copies' memory
};

// The plan for a state point: psi resolved to 1/40 of the persistence time the paper's law
// predicts (Psi gammadot = 0.35 I^1/2), lags to 20 times it; bins a small fraction of the
// expected widths.
MeasurementPlan plan_for(double inertial_number, double softness, double dt, double samples_per_strain,
                         std::size_t profile_bins);

}  // namespace grainflow
