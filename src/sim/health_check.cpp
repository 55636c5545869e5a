#include "grainflow/sim/health_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace grainflow {

WorstOverlap worst_overlap(const Simulation& sim) {
  const Particles& p = sim.particles();
  const VerletList& list = sim.pairs();
  const LeesEdwardsBox& box = sim.box();
  WorstOverlap w;
  for (std::size_t c = 0; c < list.pair_count(); ++c) {
    const std::uint32_t i = list.owner[c], j = list.partner[c];
    const ImageDisplacement r = box.minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    const double gap = std::sqrt(r.dx * r.dx + r.dy * r.dy) - p.radius[i] - p.radius[j];
    const double fraction = -gap / (2.0 * std::min(p.radius[i], p.radius[j]));
    if (fraction > w.fraction || !std::isfinite(fraction)) {
      w = {fraction, p.id[i], p.id[j]};
      if (!std::isfinite(fraction)) break;
    }
  }
  return w;
}

HealthCheck check_health(const Simulation& sim, const HealthLimits& limits) {
  HealthCheck h;
  h.overlap = worst_overlap(sim);
  const Stress k = sim.kinetic_stress();
  h.kinetic_stress = std::max(std::abs(k.xx), std::abs(k.yy)) / sim.params().pressure.target;
  char where[160];
  std::snprintf(where, sizeof where, " at step %lld (time %.6g t_i, strain %.6g)", static_cast<long long>(sim.steps()),
                sim.time(), sim.strain());
  char msg[320];
  const WorstOverlap& w = h.overlap;
  if (!(w.fraction <= limits.max_overlap)) {
    std::snprintf(msg, sizeof msg,
                  "overlap of grains %u and %u is %.3g of the smaller diameter, above the limit %.3g (--max-overlap)",
                  w.id_i, w.id_j, w.fraction, limits.max_overlap);
    h.problem = msg + std::string(where);
  } else if (!(h.kinetic_stress <= limits.max_kinetic_stress)) {
    std::snprintf(msg, sizeof msg, "energy runaway: the kinetic normal stress is %.3g P, above the limit %.3g P",
                  h.kinetic_stress, limits.max_kinetic_stress);
    h.problem = msg + std::string(where);
  }
  return h;
}

}  // namespace grainflow
