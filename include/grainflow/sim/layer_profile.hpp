#pragma once
// Profiles across the flow, in bins of the reduced height y/Ly: the solid fraction, the mean
// velocity and the stress of each horizontal layer, from one state of a simulation (read only).
// In a steady state the time-averaged shear stress must be the same in every layer (momentum
// balance: d sigma_xy / dy = 0), whatever the velocity profile; a layer of lower sigma_xy
// means the flow is still accelerating or decelerating there.
//
// Method (Irving & Kirkwood 1950, J. Chem. Phys. 18, 817, with the straight path between the
// two centres; Todd, Evans & Daivis 1995, Phys. Rev. E 52, 1627, for the method of planes it
// averages): a contact's virial f_a r_b is shared between the bins its branch vector crosses,
// in proportion to the length of r_y in each (a branch vector with r_y = 0 goes to the bin of
// its first grain); a grain's kinetic part m u_a u_b goes to the bin of its centre, with
// u = v - gammadot (y - Ly/2) e_x; each bin's sums are divided by its area Lx Ly / bins. The
// bins' stresses average exactly to Simulation::stress(). The solid fraction counts each
// disk's area in the bin of its centre.
#include <cstddef>
#include <vector>

#include "grainflow/core/parallel.hpp"
#include "grainflow/sim/simulation.hpp"

namespace grainflow {

struct LayerProfile {
  std::vector<double> phi;          // solid fraction of each bin
  std::vector<double> vx;           // mean v_x of the grains whose centre is in the bin [d/t_i]
  std::vector<double> grains;       // how many centres are in the bin
  std::vector<double> sxy_contact;  // contact part of sigma_xy [P], compression-positive
  std::vector<double> sxy_kinetic;  // kinetic part of sigma_xy [P]
  std::vector<double> syy;          // total sigma_yy [P]
  std::size_t bins() const { return phi.size(); }
  double sxy(std::size_t b) const { return sxy_contact[b] + sxy_kinetic[b]; }
};

// The layers of the present state, in `bins` bins of y/Ly (bins >= 1); on the simulation's
// threads, with `scratch` for the chunk sums (the same bits on any number of threads)
LayerProfile layer_profile(const Simulation& sim, std::size_t bins, ChunkSums& scratch);
inline LayerProfile layer_profile(const Simulation& sim, std::size_t bins) {
  ChunkSums scratch;
  return layer_profile(sim, bins, scratch);
}

}  // namespace grainflow
