#pragma once
// Initial state: random non-overlapping disks (random sequential addition in a square cell),
// compressed isotropically to the target pressure with the same contact law, at rest.
#include <atomic>
#include <cstdint>
#include <string>

#include "grainflow/sim/health_check.hpp"
#include "grainflow/sim/simulation.hpp"

namespace grainflow {

// How the N diameters represent the uniform distribution on [d_min, d_max]:
// - Quantiles: the N midpoint quantiles d_min + (k + 1/2)(d_max - d_min)/N, in a random order. Every
//   seed then holds the same set of sizes, so the seed-to-seed scatter of an observable is the flow's
//   own, not that of the realised size distribution (docs/model.md section 2, docs/error-bars.md).
// - Independent: N independent uniform draws (the sample mean diameter scatters by
//   (d_max - d_min)/sqrt(12 N) between seeds).
enum class SizeSampling { Quantiles, Independent };
// the law of the diameters on [d_min, d_max] (docs/model.md section 2): uniform in d (the
// model, the paper's "d +- 20%"), or a variant (issue 21) uniform in area, d^2 uniform
enum class SizeLaw { UniformDiameter, UniformArea };
const char* to_string(SizeLaw l);
SizeLaw size_law_from_string(const std::string& name, const std::string& field);
const char* to_string(GrainBody b);
GrainBody grain_body_from_string(const std::string& name, const std::string& field);
const char* to_string(SizeSampling s);
// "quantiles" or "independent"; anything else throws InputError naming `field`
SizeSampling size_sampling_from_string(const std::string& name, const std::string& field);

struct PackingSpec {
  std::size_t n = 10000;
  double d_min = 0.8, d_max = 1.2;  // diameters uniform in [d_min, d_max] [d]
  SizeSampling sizes = SizeSampling::Quantiles;
  GrainBody body = GrainBody::Disk;
  SizeLaw law = SizeLaw::UniformDiameter;
  double initial_fraction = 0.4;  // solid fraction of the random gas before compression
  std::uint64_t seed = 1;
  double aspect = 1.0;  // Lx / Ly of the cell (the compression keeps it, to a few per cent)
};

struct RandomGas {
  Particles grains;
  LeesEdwardsBox box;
};

RandomGas random_gas(const PackingSpec& spec, double density);

// the least dissipative restitution a packing is compressed with
inline constexpr double kPreparationRestitution = 0.5;

// How the gas is brought to rest at P (docs/model.md section 11):
// - Compression: molecular dynamics under the isotropic control (response 10 t_i) until the
//   kinetic energy per grain is below 1e-5 P d^2; the method of every record before issue 32.
//   Its time grows with N (18, 32 and 92 t_i at 10^3, 10^4 and 10^5): the long-wavelength
//   modes, which the contacts' dashpots hardly damp, hold the energy.
// - Fire: a denser gas (kFireInitialFraction), the same control (response 5 t_i) with FIRE's
//   quench after every step (integrate/fire_quench.hpp), at a coarser step (n_c =
//   kFireStepsPerCollision), until the rms net force on a grain is below kFireForceTolerance
//   P d: a test of mechanical equilibrium, which the FIRE stops cannot pass by zeroing the
//   velocities.
enum class PreparationMethod { Compression, Fire };
const char* to_string(PreparationMethod m);
PreparationMethod preparation_method_from_string(const std::string& name, const std::string& field);
// the n_c of a FIRE preparation (the run's own when that is smaller): the packing is brought to
// rest, not followed in time, and velocity Verlet holds to n_c = 1.75 (docs/robustness.md)
inline constexpr double kFireStepsPerCollision = 20.0;
// the random gas of a FIRE preparation starts denser than the compression method's 0.4: at
// N = 10^4 it then ends after a median 19 t_i instead of 23.5 (5 seeds); 0.48 gains no more
// within the seeds' spread, and 0.5 is past what random sequential addition reaches
inline constexpr double kFireInitialFraction = 0.45;
// a FIRE preparation ends when the rms net contact force on a grain is below this times P d; the
// compression method ended at 1.0e-2 at N = 10^4 and 1.9e-2 at 10^3 (K = 1e-3, seed 1:
// docs/performance.md "Large cells")
inline constexpr double kFireForceTolerance = 1e-2;

struct CompressionReport {
  double time = 0.0;  // [t_i]
  std::int64_t steps = 0;
  double solid_fraction = 0.0;
  double sigma_xx_over_P = 0.0, sigma_yy_over_P = 0.0;  // averaged over the last check window
  double kinetic_energy_per_grain = 0.0;                // [P d^2], translation and rotation of every grain
  double free_spin_energy_per_grain = 0.0;              // [P d^2], of that: the spin of grains touching nothing
  double rms_force_over_Pd = 0.0;                       // sqrt(<|F_i|^2>) / (P d), the net contact force on a grain
  std::int64_t fire_stops = 0;                          // FIRE's uphill stops (Fire only)
  bool converged = false;
};

// sqrt(<|F_i|^2>) over the grains [P d], from the net contact forces of the last evaluation
double rms_net_force(const Simulation& sim);

// Isotropic compression (x and y each held at P) until both normal stresses, averaged over a
// window, are within 1% of P and the grains are at rest, or max_time passes:
// - Compression: windows of 2 t_i; at rest when the kinetic energy per grain is < 1e-5 P d^2,
//   leaving out the spin of grains that touch nothing (no contact can ever take it away, and it
//   carries no stress);
// - Fire: windows of 1 t_i; at rest when the rms net force on a grain is < kFireForceTolerance P d.
// The state's health is checked every window: a blow-up throws SimulationError with the
// diagnostic. If `steps_done` is given, the steps made so far are stored in it after every
// step (for a watcher on another thread).
CompressionReport compress_to_pressure(Simulation& sim, double max_time = 2000.0, const HealthLimits& limits = {},
                                       std::atomic<std::int64_t>* steps_done = nullptr,
                                       PreparationMethod method = PreparationMethod::Compression);

// Start shearing at rate gd: the affine velocity profile gd (y - Ly/2) e_x and the mean
// rotation -gd/2 are added to the grains (unless from_rest: then the grains start at rest and
// only the Lees-Edwards images move), the height control takes over with response time
// response_time [t_i].
void start_shear(Simulation& sim, double gd, double response_time, bool from_rest = false);

}  // namespace grainflow
