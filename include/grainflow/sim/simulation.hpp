#pragma once
// One simulation: const parameters, the state (grains, cell, contacts), the workspace, and a
// step() whose comments tell the pipeline. Nothing here is global: many simulations can run
// side by side, each on its own threads.
#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "grainflow/contact/contact_law.hpp"
#include "grainflow/core/parallel.hpp"
#include "grainflow/geometry/lees_edwards_box.hpp"
#include "grainflow/integrate/pressure_control.hpp"
#include "grainflow/integrate/velocity_verlet.hpp"
#include "grainflow/neighbor/rebuild_criterion.hpp"
#include "grainflow/neighbor/verlet_list.hpp"
#include "grainflow/state/contact_history.hpp"
#include "grainflow/state/particles.hpp"

namespace grainflow {

// How the cell lengths move: fixed, y held at sigma_yy = P (shear), or x and y each held at P
// (isotropic compression during preparation).
enum class CellControl { Fixed, NormalStressY, IsotropicXY };

struct SimParams {
  ContactSpec contact;
  double density = 1.0;               // rho, areal [mass/d^2]
  double steps_per_collision = 50.0;  // n_c: dt = t_c(smallest pair) / n_c
  double skin = 0.2;                  // Verlet skin [d]
  CellControl control = CellControl::NormalStressY;
  // the mean shear flow follows the height control's rescale of y (CellRescale::mean_flow);
  // false: positions only, the scheme before issue 20 (its boundary slip: docs/model.md
  // "Homogeneity"), kept for that comparison
  bool mean_flow_follows_height = true;
  int sort_every_builds = 10;  // reorder grains along the cells every so many list builds (0: never)
  PressureControl pressure;    // target and response time
  int threads = 1;
  // fewest grains per OpenMP thread: smaller runs use fewer threads than asked, since below it
  // the parallel regions cost more than they share (N = 1000 runs 1.36x faster on 1 thread
  // than on 2, N = 10^4 1.87x faster on 2: docs/performance.md); results do not depend on it
  std::size_t min_grains_per_thread = 2500;
  // the same for the measurement's loops (sim/measurement_threads.hpp), which do less work a
  // grain than a step: at 10^4 grains they ran slower on two threads than on one
  std::size_t min_grains_per_measurement_thread = 25000;
};

// Stress in the compression-positive convention, sigma_ab = (1/A) [sum_c f_a r_b + sum_i m u_a u_b],
// f the force on j from i, r = r_j - r_i, u the velocity relative to the mean shear flow.
struct Stress {
  double xx = 0, xy = 0, yx = 0, yy = 0;
};

struct ForceSummary {
  Stress contact;             // contact part (virial / area)
  double stiffness_xx = 0.0;  // affine stiffness -d sigma_xx / d ln Lx from the contacts
  double stiffness_yy = 0.0;
  double contacts = 0.0;  // pairs bearing force (overlap > 0 and f_n > 0)
  double sliding = 0.0;   // of those, at the Coulomb limit this step
};

// Grains a block of the force pass holds: one thread runs a block's pairs (its grains' rows)
// and adds each force to both grains straight away, but to a partner in a later block only
// through the pair's slot, after the barrier. In the grains' row order of list cells a grain's
// partners lie within about two rows of cells ahead, about 2 sqrt(N) grains, so blocks of about
// 8 sqrt(N) grains (whole grain chunks) send a small share of the pairs through slots (the
// share, measured: docs/performance.md "Forces without slots"). It depends on N alone, never on
// the thread count: each grain's sum has the same order, and the same bits, on any count.
std::size_t force_block_grains(std::size_t n);

// Wall time spent in each stage of step() [s], for the benchmark's breakdown.
struct PhaseTimes {
  double integrate = 0, pressure = 0, neighbor = 0, forces = 0;
};

class Simulation {
 public:
  Simulation(SimParams params, Particles grains, LeesEdwardsBox box);

  void step();
  void run_steps(std::int64_t n) {
    for (std::int64_t k = 0; k < n; ++k) step();
  }

  const SimParams& params() const { return params_; }
  const ContactLaw& law() const { return law_; }
  double dt() const { return dt_; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  double strain() const { return strain_; }
  std::int64_t list_builds() const { return list_builds_; }
  const PhaseTimes& phase_times() const { return phase_times_; }
  void reset_phase_times() { phase_times_ = {}; }

  const Particles& particles() const { return p_; }
  Particles& particles_mut() { return p_; }
  const LeesEdwardsBox& box() const { return box_; }
  const VerletList& pairs() const { return list_; }
  const ContactHistory& history() const { return history_; }
  // replace the springs (keyed to the present list), e.g. from a saved state
  void set_history(ContactHistory h);

  // contact part, stiffness and counts from the last force evaluation
  const ForceSummary& forces() const { return summary_; }
  // kinetic part from the current velocities (relative to the mean shear flow)
  Stress kinetic_stress() const;
  Stress stress() const;  // contact + kinetic
  double solid_fraction() const;
  double kinetic_energy() const;  // total, lab frame, translation + rotation
  double coordination() const { return 2.0 * summary_.contacts / static_cast<double>(p_.size()); }

  // Per-pair forces of the last evaluation, on `owner` from `partner` [P d]; only if that
  // evaluation kept them (keep_pair_forces), else a std::logic_error names the step.
  const std::vector<double>& pair_fx() const;
  const std::vector<double>& pair_fy() const;
  // Whether the following evaluations keep every pair's force in its slot for pair_fx() (by
  // default they do). Without it a step adds each force straight into its two grains and writes
  // only the pairs into later blocks (force_block_grains), a third less memory traffic at 10^6
  // grains; the grains' forces and the dynamics are the same bits either way. The shear loop
  // keeps them only for a step whose sample reads them (StepObserver::reads_pair_forces).
  void keep_pair_forces(bool keep) { keep_pair_forces_ = keep; }
  bool pair_forces_kept() const { return pair_forces_kept_; }

  void set_control(CellControl c) { params_.control = c; }
  void set_pressure_control(PressureControl pc) { params_.pressure = pc; }
  void set_shear_rate(double gd) { box_.set_shear_rate(gd); }
  void set_time(double t, std::int64_t steps, double strain) {
    time_ = t;
    steps_ = steps;
    strain_ = strain;
  }
  void set_shift(double s) { box_.set_shift(s); }

  // Exact state for checkpoints (every column, the list, springs, displacement since the
  // build, stresses, clocks): restored onto a simulation made with the same parameters, the
  // run continues bitwise as if it had never stopped.
  nlohmann::json exact_state() const;
  void restore_exact_state(const nlohmann::json& j);

  // force a rebuild (after the state was changed from outside) and re-evaluate the forces of
  // the present state; idempotent: the springs are not advanced
  void refresh();

 private:
  void rebuild_list();
  void sort_grains();
  void update_pair_constants();  // damping of each pair and its force slots, after a new list
  // Pair forces; each spring advances by v_t spring_dt (0: evaluate without advancing). With
  // second_kick, each grain then gets the second half kick and the kinetic stress is summed,
  // in the same parallel region; returns the first thread's time in those two [s].
  struct SecondKickTimes {
    double kick = 0.0, kinetic = 0.0;
  };
  SecondKickTimes compute_forces(double spring_dt, bool second_kick);
  CellRescale cell_rescale();

  SimParams params_;
  ContactLaw law_;
  double dt_ = 0.0;
  Particles p_;
  LeesEdwardsBox box_;
  VerletList list_;
  ContactHistory history_;
  DisplacementSinceBuild moved_;
  double longest_contact_ = 0.0;

  // per-pair workspace, in list order
  std::vector<double> pair_gamma_, pair_fx_, pair_fy_, pair_ft_;
  // the rolling-resistance variant's torque R* f_r on the owner (-R* f_r on the partner); empty without
  std::vector<double> pair_tr_;
  // 1 where a pair's force slots or spring may be non-zero (it touched at the last evaluation,
  // or its spring was carried over): only those need clearing when the pair is apart
  std::vector<std::uint8_t> pair_live_;
  std::vector<std::array<double, 8>> partials8_;
  ChunkClaims block_claims_;
  bool keep_pair_forces_ = true;
  bool pair_forces_kept_ = false;  // the last evaluation's slots are all its forces
  mutable std::vector<std::array<double, 3>> partials3_;
  ForceSummary summary_;
  Stress kinetic_;  // kinetic stress at the end of the last step

  PhaseTimes phase_times_;
  double time_ = 0.0, strain_ = 0.0;
  std::int64_t steps_ = 0, list_builds_ = 0;
};

// Time step rule: dt = t_c / n_c with t_c the collision time of the two smallest grains.
double stable_time_step(const Particles& p, const ContactLaw& law, double steps_per_collision);

// A simulation made with `params` from a checkpoint's exact_state() alone: its grains, cell and
// everything exact_state() holds (the run goes on bitwise).
std::unique_ptr<Simulation> restore_simulation(SimParams params, const nlohmann::json& exact);

}  // namespace grainflow
