#pragma once
// What one state point's run is: its parameters (ShearRunSpec), their validation, the
// canonical parameter set that keys its record and checkpoint, and what follows from them
// (the simulation's parameters, the time-step scale, the height control's response time).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "grainflow/sim/health_check.hpp"
#include "grainflow/sim/preparation.hpp"
#include "grainflow/sim/simulation.hpp"

namespace grainflow {

// How far a run has got, for a watcher on another thread (relaxed atomics: each is a count
// that only grows during a run; run_shear resets them when it starts).
struct RunCounters {
  std::atomic<std::int64_t> preparation_steps{0};  // preparation steps done
  std::atomic<std::int64_t> shear_steps{0};        // shear steps done (counting those before a checkpoint)
  std::atomic<std::int64_t> shear_steps_max{0};    // the shear's steps at most; 0 until it starts
  std::atomic<int> runs_done{0};                   // runs finished (replicas count one each)
};

struct ShearRunSpec {
  double inertial_number = 0.1;  // I = gammadot t_i
  double softness = 1e-3;        // K = P d / k_n
  std::size_t n = 10000;         // grains
  double strain = 5.0;           // sheared strain units after the start of shear
  std::uint64_t seed = 1;
  int threads = 1;
  // see SimParams (its default, stated once); tests lower it to run small systems threaded
  std::size_t min_grains_per_thread = SimParams{}.min_grains_per_thread;
  std::size_t min_grains_per_measurement_thread = SimParams{}.min_grains_per_measurement_thread;
  double steps_per_collision = 50.0;  // n_c
  double skin = 0.2;                  // [d]; the front ends choose it by the state point (skin_for) when not given
  double restitution = 0.5;
  double friction = 0.5;
  double kt_over_kn = 0.5;
  double polydispersity = 0.2;                           // diameters uniform in d (1 - w, 1 + w): the paper's d +- 20%
  SizeSampling size_sampling = SizeSampling::Quantiles;  // how the N diameters sample that law
  GrainBody grain_body = GrainBody::Disk;                // a variant (issue 21): sphere masses and moments
  SizeLaw size_law = SizeLaw::UniformDiameter;           // a variant (issue 21): uniform in area
  // how the packing is brought to rest at P (preparation.hpp): FIRE since issue 32's test found
  // the sheared state does not remember it (docs/performance.md "Large cells"); a record without
  // the key was prepared by Compression (run_parameters)
  PreparationMethod preparation = PreparationMethod::Fire;
  // > 1: the packing is one of N / tiles^2 grains, prepared so and repeated tiles x tiles times
  // (sim/tiled_packing.hpp); in the record's parameters and packing key only when > 1
  int tiles = 1;
  bool single_damping = false;       // a variant (issue 21): every pair the dashpot of two mean grains
  bool unclipped_dashpot = false;    // a variant (issue 21): the normal dashpot may pull
  double tangential_damping = 0.0;   // a variant (issue 21): gamma_t / gamma_n, 0 for none
  double rolling_friction = 0.0;     // a variant (issue 21): mu_r of rolling resistance, 0 for none
  double response_strain = 1.0;      // pressure-control response time, in strain units ...
  double response_time_max = 0.0;    // ... capped at this many t_i (0: no cap); see response_time()
  double samples_per_strain = 20.0;  // the paper: 300 samples over 15 strain units
  double target_error = 0.0;         // > 0: stop once F, dv and A have this relative error ...
  double target_error_psi = 0.0;     // ... and Psi_gd this one (0: target_error)
  double min_strain = 5.0;           // bounds of a run with a target error [strain units]
  double max_strain = 100.0;
  int replicas = 1;  // independent seeds seed, seed+1, ...; averaged
  std::size_t profile_bins = 10;
  // diagnostics of the flow's homogeneity (docs/model.md "Homogeneity"); in the record's
  // parameters only when not at their defaults, so that existing records keep their keys
  double aspect = 1.0;                      // Lx / Ly of the cell
  bool start_from_rest = false;             // shear started with the grains at rest, not the affine profile
  bool positions_only_rescale = false;      // the height control's rescale leaves v_x alone (the old scheme)
  std::string prepared_in, prepared_out;    // reuse / save the compressed packing
  std::string snapshot;                     // write the final state for OVITO (extended XYZ)
  std::string checkpoint;                   // resume from / save the run's full state here
  double checkpoint_interval_s = 300.0;     // wall seconds between checkpoints
  double wall_limit_s = 0.0;                // > 0: checkpoint and stop (RunInterrupted) after this
  double max_overlap = 0.25;                // blow-up limit: overlap / smaller diameter (health_check.hpp)
  std::string failure_state;                // where a blown-up run saves its state (default: checkpoint + .failed.json)
  std::atomic<double>* progress = nullptr;  // if set: the fraction of the shear steps done
  RunCounters* counters = nullptr;          // if set: updated as the run goes

  // Throws InputError naming the flag and its allowed range.
  void validate() const;
  // the grains the preparation moves: the tile's, N / tiles^2
  std::size_t preparation_grains() const {
    return n / (static_cast<std::size_t>(tiles) * static_cast<std::size_t>(tiles));
  }
};

// Particle-steps of a run of n grains whose preparation moved prep_n of them (a tiled packing's
// tile): an untiled run's in the form of the records before tiling, to the bit (shards balance
// on it)
inline double particle_steps(double n, double prep_n, double prep_steps, double shear_steps) {
  return prep_n == n ? n * (prep_steps + shear_steps) : prep_n * prep_steps + n * shear_steps;
}

using Progress = std::function<void(const std::string&)>;

// A run stopped by its wall limit after writing its checkpoint: run it again to continue.
class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The accepted state points (docs/robustness.md, "The accepted range"): the dense regime and
// the rigid limit of the paper's model, t_c < t_i < 1/gammadot, with t_c = sqrt(K) t_i. Outside
// them the grid I in {0.9, 1.5, 3, 10} x K in {1e-5, 1e-3, 1e-1} at N = 1000 found no steady
// state or blew up; they are refused before anything runs.
inline constexpr double kMaxInertialNumber = 1.0;  // t_i < 1/gammadot
inline constexpr double kMaxSoftness = 1e-2;       // K << 1: overlaps of a few per cent
inline constexpr double kMaxCollisionShear =
    0.05;  // t_c gammadot = I sqrt(K): a collision short against the shear time

// Every parameter that changes a run's result, canonically ordered (a database key; what a
// checkpoint must match to be resumed).
nlohmann::json run_parameters(const ShearRunSpec& s);

// The fewest grains whose cell stays wider than twice the pair reach up to kDensestFraction,
// as the minimum-image Verlet list needs.
inline constexpr double kDensestFraction = 0.92;
std::size_t smallest_grain_count(const ShearRunSpec& s);

// Duration of a binary collision of the two smallest grains the run can hold (d = 1 - w), the
// time the step is a fraction of: dt = t_c / n_c [t_i].
double smallest_pair_collision_time(const ShearRunSpec& s);

// The Verlet skin a run gets when none is given (`run`, `bench`, a sweep without "skin"): the one
// that balances the list's builds against its extra pairs. A build comes when the grains'
// fluctuations have moved about a skin, so builds a step go as v dt / skin, and the pairs as
// a + b skin; their sum is least at skin ~ sqrt(v dt) (docs/performance.md "The skin").
// 0.2 d (every record before it) up to I ~ 0.1 at K = 1e-3 and n_c = 20, 0.45 d at I = 0.9;
// 0.2 in a cell too small for the wider reach.
double skin_for(const ShearRunSpec& s);
// s.validate(), with a skin not given (NaN: `run`'s and a sweep's "none named") then chosen by
// skin_for; validated first with the earlier default, since skin_for needs a valid contact law
// whose errors validate() names by flag.
void validate_choosing_skin(ShearRunSpec& s);

// The height control's response time tau [t_i] during the shear: response_strain / gammadot,
// capped at response_time_max t_i when that is set (docs/model.md section 6).
double response_time(const ShearRunSpec& s);

// The relative error Psi_gd must reach with --target-error: its own target, else target_error.
inline double psi_target_error(const ShearRunSpec& s) {
  return s.target_error_psi > 0.0 ? s.target_error_psi : s.target_error;
}

// The simulation's parameters for this run (contact law, time step, threads, height control).
SimParams sim_params(const ShearRunSpec& s);

// What a prepared packing depends on (the run's parameters fixed before shearing starts):
// reusing a packing is refused if any differs.
nlohmann::json packing_key(const ShearRunSpec& s);

// The blow-up limits of this run (health_check.hpp).
HealthLimits health_limits(const ShearRunSpec& s);

}  // namespace grainflow
