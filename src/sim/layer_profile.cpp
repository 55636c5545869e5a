#include "grainflow/sim/layer_profile.hpp"
#include "grainflow/sim/measurement_threads.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace grainflow {

namespace {

// Add w to the bins that the segment [y0, y1] (unwrapped, y0 <= y1, at most one cell long)
// crosses, in proportion to its length in each; bins are periodic of height h.
void share_over_bins(double* into, std::size_t bins, double y0, double y1, double h, double w) {
  const auto nb = static_cast<long long>(bins);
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

LayerProfile layer_profile(const Simulation& sim, std::size_t bins, ChunkSums& scratch) {
  bins = std::max<std::size_t>(1, bins);
  const Particles& p = sim.particles();
  const LeesEdwardsBox& box = sim.box();
  const double ly = box.ly(), h = ly / static_cast<double>(bins);
  const double bin_area = box.lx() * h;
  const double gd = box.shear_rate(), y_mid = 0.5 * ly;
  const int threads = measurement_threads(sim);
  LayerProfile out;

  // grains: area, velocity and kinetic stress in the bin of the centre; each chunk of grains
  // sums [phi, vx, grains, sxy_kinetic, syy] of every bin (core/parallel.hpp)
  enum { kPhi, kVx, kGrains, kSxyKinetic, kSyy, kGrainSums };
  const std::vector<double> g = chunked_sums(
      p.size(), kGrainChunk, kGrainSums * bins, threads, scratch, [&](std::size_t lo, std::size_t hi, double* s) {
        for (std::size_t i = lo; i < hi; ++i) {
          const auto b = std::min(bins - 1, static_cast<std::size_t>(p.y[i] / h));
          const double m = p.mass(i);
          const double ux = p.vx[i] - gd * (p.y[i] - y_mid), uy = p.vy[i];
          s[kPhi * bins + b] += std::numbers::pi * p.radius[i] * p.radius[i];
          s[kVx * bins + b] += p.vx[i];
          s[kGrains * bins + b] += 1.0;
          s[kSxyKinetic * bins + b] += m * ux * uy;
          s[kSyy * bins + b] += m * uy * uy;
        }
      });

  // contacts: the virial (force on j from i) x (r_j - r_i) along the branch vector, each chunk
  // of pairs summing [sxy_contact, syy_contact] of every bin
  const VerletList& list = sim.pairs();
  const std::vector<double>& fx = sim.pair_fx();  // on the owner i from its partner j
  const std::vector<double>& fy = sim.pair_fy();
  const std::vector<double>& c = chunked_sums(
      list.pair_count(), kPairChunk, 2 * bins, threads, scratch, [&](std::size_t lo, std::size_t hi, double* s) {
        for (std::size_t k = lo; k < hi; ++k) {
          if (fx[k] == 0.0 && fy[k] == 0.0) continue;
          const std::uint32_t i = list.owner[k], j = list.partner[k];
          const ImageDisplacement r = box.minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
          const double y0 = std::min(p.y[i], p.y[i] + r.dy), y1 = std::max(p.y[i], p.y[i] + r.dy);
          share_over_bins(s, bins, y0, y1, h, -fx[k] * r.dy);
          share_over_bins(s + bins, bins, y0, y1, h, -fy[k] * r.dy);
        }
      });

  out.phi.resize(bins), out.vx.resize(bins), out.grains.resize(bins);
  out.sxy_contact.resize(bins), out.sxy_kinetic.resize(bins), out.syy.resize(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    out.grains[b] = g[kGrains * bins + b];
    out.phi[b] = g[kPhi * bins + b] / bin_area;
    out.vx[b] = out.grains[b] > 0.0 ? g[kVx * bins + b] / out.grains[b] : 0.0;
    out.sxy_contact[b] = c[b] / bin_area;
    out.sxy_kinetic[b] = g[kSxyKinetic * bins + b] / bin_area;
    out.syy[b] = (g[kSyy * bins + b] + c[bins + b]) / bin_area;
  }
  return out;
}

}  // namespace grainflow
