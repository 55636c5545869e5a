#pragma once
// Initial state: random non-overlapping disks (random sequential addition in a square cell),
// compressed isotropically to the target pressure with the same contact law, at rest.
#include <atomic>
#include <cstdint>

#include "grainflow/sim/health_check.hpp"
#include "grainflow/sim/simulation.hpp"

namespace grainflow {

struct PackingSpec {
  std::size_t n = 10000;
  double d_min = 0.8, d_max = 1.2;  // diameters uniform in [d_min, d_max] [d]
  double initial_fraction = 0.4;    // solid fraction of the random gas before compression
  std::uint64_t seed = 1;
};

struct RandomGas {
  Particles grains;
  LeesEdwardsBox box;
};

RandomGas random_gas(const PackingSpec& spec, double density);

// the least dissipative restitution a packing is compressed with
inline constexpr double kPreparationRestitution = 0.5;

struct CompressionReport {
  double time = 0.0;  // [t_i]
  std::int64_t steps = 0;
  double solid_fraction = 0.0;
  double sigma_xx_over_P = 0.0, sigma_yy_over_P = 0.0;  // averaged over the last check window
  double kinetic_energy_per_grain = 0.0;                // [P d^2]
  bool converged = false;
};

// Isotropic compression (x and y each held at P) until both normal stresses, averaged over a
// window of 2 t_i, are within 1% of P and the grains are nearly at rest (kinetic energy per
// grain < 1e-5 P d^2), or max_time passes. The state's health is checked every window: a
// blow-up throws SimulationError with the diagnostic. If `steps_done` is given, the steps made
// so far are stored in it after every step (for a watcher on another thread).
CompressionReport compress_to_pressure(Simulation& sim, double max_time = 2000.0, const HealthLimits& limits = {},
                                       std::atomic<std::int64_t>* steps_done = nullptr);

// Start shearing at rate gd: the affine velocity profile gd (y - Ly/2) e_x and the mean
// rotation -gd/2 are added to the grains, the height control takes over.
void start_shear(Simulation& sim, double gd, double response_strain);

}  // namespace grainflow
