#pragma once
// The threads a measurement's loops over grains, pairs or grid rows run on: the run's once the
// cell is large enough that a loop outweighs the cost of a parallel region (about 4 us on two
// threads here), fewer below (SimParams::min_grains_per_measurement_thread). At 10^4 grains and
// (0.9, 1e-3) the threaded measurement took 47 us a step against 38 serial; at 10^5 its sums
// took half the time (docs/performance.md "Large cells"). Every loop sums fixed chunks in
// order, so the record is the same bits on any number of threads.
#include <algorithm>
#include <cstddef>

#include "grainflow/sim/simulation.hpp"

namespace grainflow {

inline int measurement_threads(const Simulation& sim) {
  const std::size_t per = std::max<std::size_t>(1, sim.params().min_grains_per_measurement_thread);
  const auto most = static_cast<int>(std::max<std::size_t>(1, sim.particles().size() / per));
  return std::min(sim.params().threads, most);
}

}  // namespace grainflow
