#include "grainflow/run/shear_loop.hpp"

namespace grainflow {

LoopStop ShearLoop::run(Simulation& sim, std::int64_t k_done, std::int64_t k_last) const {
  LoopStop stop;
  for (std::int64_t k = k_done + 1; k <= k_last && stop.kind == LoopStop::Kind::None; ++k) {
    bool read = false;
    for (const StepObserver* o : observers_) read = read || (k % o->cadence() == 0 && o->reads_pair_forces(k));
    sim.keep_pair_forces(read);
    sim.step();
    for (StepObserver* o : observers_)
      if (k % o->cadence() == 0) o->after_step(sim, k, stop);
  }
  sim.keep_pair_forces(true);
  return stop;
}

}  // namespace grainflow
