#include "grainflow/sim/layer_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace grainflow {

namespace {

// Add w to the bins that the segment [y0, y1] (unwrapped, y0 <= y1, at most one cell long)
// crosses, in proportion to its length in each; bins are periodic of height h.
void share_over_bins(std::vector<double>& into, double y0, double y1, double h, double w) {
  const auto nb = static_cast<long long>(into.size());
  auto bin_of = [&](long long k) { return static_cast<std::size_t>(((k % nb) + nb) % nb); };
  const double len = y1 - y0;
  long long k = static_cast<long long>(std::floor(y0 / h));
  if (!(len > 1e-12 * h)) {
    into[bin_of(k)] += w;
    return;
  }
  double lo = y0;
  while (lo < y1) {
    const double hi = std::min(y1, static_cast<double>(k + 1) * h);
    into[bin_of(k)] += w * (hi - lo) / len;
    lo = hi;
    ++k;
  }
}

}  // namespace

LayerProfile layer_profile(const Simulation& sim, std::size_t bins) {
  bins = std::max<std::size_t>(1, bins);
  const Particles& p = sim.particles();
  const LeesEdwardsBox& box = sim.box();
  const double ly = box.ly(), h = ly / static_cast<double>(bins);
  const double bin_area = box.lx() * h;
  const double gd = box.shear_rate(), y_mid = 0.5 * ly;
  LayerProfile out;
  out.phi.assign(bins, 0.0);
  out.vx.assign(bins, 0.0);
  out.grains.assign(bins, 0.0);
  out.sxy_contact.assign(bins, 0.0);
  out.sxy_kinetic.assign(bins, 0.0);
  out.syy.assign(bins, 0.0);
  std::vector<double> syy_contact(bins, 0.0);

  // grains: area, velocity and kinetic stress in the bin of the centre
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto b = std::min(bins - 1, static_cast<std::size_t>(p.y[i] / h));
    const double m = p.mass(i);
    const double ux = p.vx[i] - gd * (p.y[i] - y_mid), uy = p.vy[i];
    out.phi[b] += std::numbers::pi * p.radius[i] * p.radius[i];
    out.vx[b] += p.vx[i];
    out.grains[b] += 1.0;
    out.sxy_kinetic[b] += m * ux * uy;
    out.syy[b] += m * uy * uy;
  }

  // contacts: the virial (force on j from i) x (r_j - r_i) along the branch vector
  const VerletList& list = sim.pairs();
  const std::vector<double>& fx = sim.pair_fx();  // on the owner i from its partner j
  const std::vector<double>& fy = sim.pair_fy();
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    if (fx[k] == 0.0 && fy[k] == 0.0) continue;
    const std::uint32_t i = list.owner[k], j = list.partner[k];
    const ImageDisplacement r = box.minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    const double y0 = std::min(p.y[i], p.y[i] + r.dy), y1 = std::max(p.y[i], p.y[i] + r.dy);
    share_over_bins(out.sxy_contact, y0, y1, h, -fx[k] * r.dy);
    share_over_bins(syy_contact, y0, y1, h, -fy[k] * r.dy);
  }

  for (std::size_t b = 0; b < bins; ++b) {
    out.phi[b] /= bin_area;
    out.vx[b] = out.grains[b] > 0.0 ? out.vx[b] / out.grains[b] : 0.0;
    out.sxy_contact[b] /= bin_area;
    out.sxy_kinetic[b] /= bin_area;
    out.syy[b] = (out.syy[b] + syy_contact[b]) / bin_area;
  }
  return out;
}

}  // namespace grainflow
