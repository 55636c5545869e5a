#pragma once
// The shear loop, as LAMMPS's Verlet::run with its fixes or HOOMD-blue's operations with their
// triggers: it steps the simulation and, after each step, calls every registered observer whose
// cadence divides the step number. Observers measure, check, count, checkpoint, or ask the loop
// to stop; the loop itself names none of them.
#include <cstdint>
#include <string>
#include <vector>

#include "grainflow/sim/simulation.hpp"

namespace grainflow {

// Why a loop stops early. The first stop asked wins; every observer of that step still runs
// (a checkpoint writer saves an interrupted run), and the loop ends after it.
struct LoopStop {
  enum class Kind { None, Finished, Interrupted };
  Kind kind = Kind::None;
  std::string reason;
  void ask(Kind k, std::string why) {
    if (kind == Kind::None) kind = k, reason = std::move(why);
  }
};

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  // after_step() is called after every step k with k % cadence() == 0
  virtual std::int64_t cadence() const = 0;
  // `k` counts the shear's steps from its start (a resumed run goes on counting)
  virtual void after_step(const Simulation& sim, std::int64_t k, LoopStop& stop) = 0;
  // whether its after_step(k) reads the pair forces (Simulation::pair_fx), asked before step
  // k of those it is called after: the step keeps them only then
  virtual bool reads_pair_forces(std::int64_t /*k*/) const { return false; }
  // whether its after_step(k) may end the loop as finished: that step, which may be the last,
  // keeps its pair forces too
  virtual bool may_finish(std::int64_t /*k*/) const { return false; }
};

class ShearLoop {
 public:
  // registration: observers of a step are called in the order they were added
  void add(StepObserver& observer) { observers_.push_back(&observer); }
  // steps k_done + 1 .. k_last, or until an observer asks to stop. The simulation keeps its
  // pair forces only for the steps whose observers read them and for the steps the loop may end
  // on (k_last, and those an observer may finish it after), so that a reader after the loop (a
  // snapshot) finds the last step's; after the loop, or an exception out of it, the following
  // steps keep them again (the default)
  LoopStop run(Simulation& sim, std::int64_t k_done, std::int64_t k_last) const;

 private:
  std::vector<StepObserver*> observers_;
};

}  // namespace grainflow
