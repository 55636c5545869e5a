#pragma once
// The readings of delta f and delta v that the paper's text leaves open (issue 21,
// docs/model.md section 12 "Definitions"), taken from one sample beside the standard ones:
// each is a standard deviation over the contacts or grains of that sample.
#include <cstddef>

#include "grainflow/core/parallel.hpp"
#include "grainflow/sim/simulation.hpp"

namespace grainflow {

struct DefinitionSample {
  double fy_once = 0.0;      // sd of signed f_y with each contact counted once (the pair's action) [P d]
  double f_magnitude = 0.0;  // sd of |f|, the magnitude of the contact force [P d]
  double f_normal = 0.0;     // sd of the normal force f_n [P d]
  double vy_local = 0.0;     // sd of v_y relative to the mean v_y of the grain's layer [d/t_i]
};

// `layers` layers of equal height in y for the local mean of v_y; on the simulation's threads,
// with `scratch` for the chunk sums (the same bits on any number of threads)
DefinitionSample definition_sample(const Simulation& sim, std::size_t layers, ChunkSums& scratch);
inline DefinitionSample definition_sample(const Simulation& sim, std::size_t layers) {
  ChunkSums scratch;
  return definition_sample(sim, layers, scratch);
}

}  // namespace grainflow
