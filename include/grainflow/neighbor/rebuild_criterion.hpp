#pragma once
// When must the Verlet list be rebuilt? A pair outside the list (distance >= reach + skin at
// the build) can come into contact only through (a) the grains' own displacements relative
// to the mean shear flow, (b) the mean shear itself, which slides a pair at vertical
// separation dy by gammadot dt dy along x (across the y boundary this is exactly the change
// of the Lees-Edwards shift since the build), and (c) the affine rescaling of y by the
// pressure control. The list stays valid while
//     2 D + |Delta gamma| (c_max + 2 D) + |Delta ln Ly| (c_max + skin) < skin,
// with D the largest non-affine displacement of a grain and c_max = 2 r_max the longest
// contact: a conservative bound, checked every step.
#include <cmath>
#include <vector>

namespace grainflow {

struct DisplacementSinceBuild {
  // displacement of each grain relative to the mean flow u = gammadot (y - Ly/2) e_x [d]
  std::vector<double> dx, dy;
  double strain = 0.0;        // gammadot * (t - t_build)
  double log_dilation = 0.0;  // sum of |ln(L_new/L_old)| of both axes since the build (>= |ln(L/L_build)|)

  void reset(std::size_t n) {
    dx.assign(n, 0.0);
    dy.assign(n, 0.0);
    strain = 0.0;
    log_dilation = 0.0;
  }
};

inline bool list_is_stale(double max_nonaffine_displacement, double strain, double log_dilation, double longest_contact,
                          double skin) {
  const double d = max_nonaffine_displacement;
  const double drift =
      2.0 * d + std::abs(strain) * (longest_contact + 2.0 * d) + std::abs(log_dilation) * (longest_contact + skin);
  return drift >= skin;
}

}  // namespace grainflow
