#include "grainflow/sim/definition_sample.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace grainflow {

namespace {

// running first and second moments of a sample
struct Moments {
  double n = 0.0, s1 = 0.0, s2 = 0.0;
  void add(double x) {
    n += 1.0;
    s1 += x;
    s2 += x * x;
  }
  double sd() const {
    if (n == 0.0) return 0.0;
    const double m = s1 / n;
    return std::sqrt(std::max(0.0, s2 / n - m * m));
  }
};

}  // namespace

DefinitionSample definition_sample(const Simulation& sim, std::size_t layers) {
  const Particles& p = sim.particles();
  const LeesEdwardsBox& box = sim.box();
  const VerletList& list = sim.pairs();
  const std::vector<double>& fx = sim.pair_fx();  // on the owner i from its partner j
  const std::vector<double>& fy = sim.pair_fy();

  Moments once, magnitude, normal;
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    if (fx[k] == 0.0 && fy[k] == 0.0) continue;  // not touching
    const std::uint32_t i = list.owner[k], j = list.partner[k];
    const ImageDisplacement r = box.minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    const double dist = std::hypot(r.dx, r.dy);
    // F_i = -f_n n + f_t t with n from i to j (docs/model.md section 4), so f_n = -F_i . n
    const double fn = -(fx[k] * r.dx + fy[k] * r.dy) / dist;
    once.add(fy[k]);
    magnitude.add(std::hypot(fx[k], fy[k]));
    normal.add(fn);
  }

  // v_y relative to the mean of its layer: removes any slow transverse flow of a layer
  layers = std::max<std::size_t>(1, layers);
  const double h = box.ly() / static_cast<double>(layers);
  std::vector<double> sum(layers, 0.0), count(layers, 0.0);
  std::vector<std::size_t> layer_of(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    layer_of[i] = std::min(layers - 1, static_cast<std::size_t>(std::max(0.0, p.y[i] / h)));
    sum[layer_of[i]] += p.vy[i];
    count[layer_of[i]] += 1.0;
  }
  Moments local;
  for (std::size_t i = 0; i < p.size(); ++i) local.add(p.vy[i] - sum[layer_of[i]] / count[layer_of[i]]);

  return {once.sd(), magnitude.sd(), normal.sd(), local.sd()};
}

}  // namespace grainflow
