#pragma once
// A snapshot for OVITO and for the paper's Fig. 1a, in extended XYZ (which OVITO reads):
//  - `path`: one line per grain: position (z = 0), radius, velocity, net force, grain id;
//  - `path` with ".contacts.xyz" appended: one line per force-bearing contact at its
//    midpoint, with the branch vector r_j - r_i (minimum image), the force on i and |f|.
// The cell is given as the Lattice (a Lees-Edwards cell: the shift is in the comment line).
#include <string>

#include "grainflow/sim/simulation.hpp"

namespace grainflow {

void write_snapshot(const Simulation& sim, const std::string& path);

}  // namespace grainflow
