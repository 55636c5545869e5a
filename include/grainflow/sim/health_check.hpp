#pragma once
// Blow-up detection: what a run checks of its own state, so that an instability stops with a
// diagnostic instead of writing a result. Non-finite forces and velocities are caught inside
// Simulation::step(); this adds the two signs that precede a NaN by many steps.
#include <cstddef>
#include <cstdint>
#include <string>

#include "grainflow/sim/simulation.hpp"

namespace grainflow {

struct HealthLimits {
  // largest overlap allowed, as a fraction of the smaller diameter of the pair: past about
  // half of it the contact normal, and so the linear spring, loses its meaning
  double max_overlap = 0.25;
  // largest kinetic normal stress [P]: the height control holds sigma_yy = P, so a kinetic part
  // far above P is an energy runaway, not a flow
  double max_kinetic_stress = 100.0;
};

struct WorstOverlap {
  double fraction = 0.0;             // overlap / smaller diameter
  std::uint32_t id_i = 0, id_j = 0;  // grain identities (the `id` column)
};

// Largest overlap among the listed pairs, over the smaller diameter of the pair.
WorstOverlap worst_overlap(const Simulation& sim);

struct HealthCheck {
  WorstOverlap overlap;
  double kinetic_stress = 0.0;  // largest kinetic normal stress [P]
  std::string problem;          // empty when healthy; else one line: what is wrong, where, when
};

HealthCheck check_health(const Simulation& sim, const HealthLimits& limits);

}  // namespace grainflow
