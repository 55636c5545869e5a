#include "grainflow/run/shear_loop.hpp"

namespace grainflow {

LoopStop ShearLoop::run(Simulation& sim, std::int64_t k_done, std::int64_t k_last) const {
  struct KeepAfter {  // the default again however the loop ends
    Simulation& sim;
    ~KeepAfter() { sim.keep_pair_forces(true); }
  } keep_after{sim};
  LoopStop stop;
  for (std::int64_t k = k_done + 1; k <= k_last && stop.kind == LoopStop::Kind::None; ++k) {
    bool keep = k == k_last;
    for (const StepObserver* o : observers_)
      keep = keep || (k % o->cadence() == 0 && (o->reads_pair_forces(k) || o->may_finish(k)));
    sim.keep_pair_forces(keep);
    sim.step();
    for (StepObserver* o : observers_)
      if (k % o->cadence() == 0) o->after_step(sim, k, stop);
  }
  return stop;
}

}  // namespace grainflow
