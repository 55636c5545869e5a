#include "grainflow/run/checkpoint_writer.hpp"

#include "grainflow/run/run_checkpoint.hpp"

namespace grainflow {

void CheckpointWriter::after_step(const Simulation& sim, std::int64_t k, LoopStop& stop) {
  const auto now = std::chrono::steady_clock::now();
  const bool due = std::chrono::duration<double>(now - last_).count() >= c_.interval_s;
  if (stop.kind == LoopStop::Kind::Finished || (stop.kind == LoopStop::Kind::None && !due)) return;
  write_checkpoint(c_.path, {{"key", c_.key},
                             {"k", k},
                             {"steps0", c_.steps0},
                             {"wall", clock_.total_s()},
                             {"preparation", c_.preparation},
                             {"simulation", sim.exact_state()},
                             {"measurement", measurements_.state()},
                             {"health", health_.state()}});
  last_ = std::chrono::steady_clock::now();
}

}  // namespace grainflow
