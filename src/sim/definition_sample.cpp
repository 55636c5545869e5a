#include "grainflow/sim/definition_sample.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "grainflow/core/parallel.hpp"
#include "grainflow/sim/measurement_threads.hpp"

namespace grainflow {

namespace {

// the standard deviation of a sample from its count and first two sums
double sd_of(double n, double s1, double s2) {
  if (n == 0.0) return 0.0;
  const double m = s1 / n;
  return std::sqrt(std::max(0.0, s2 / n - m * m));
}

}  // namespace

DefinitionSample definition_sample(const Simulation& sim, std::size_t layers, ChunkSums& scratch) {
  const Particles& p = sim.particles();
  const LeesEdwardsBox& box = sim.box();
  const VerletList& list = sim.pairs();
  const std::vector<double>& fx = sim.pair_fx();  // on the owner i from its partner j
  const std::vector<double>& fy = sim.pair_fy();
  const int threads = measurement_threads(sim);

  // moments over the touching pairs, in fixed chunks of pairs (core/parallel.hpp): [n, sum, sum
  // of squares] of the signed f_y, of |f| and of f_n
  const std::vector<double>& f = chunked_sums(
      list.pair_count(), kPairChunk, 7, threads, scratch, [&](std::size_t lo, std::size_t hi, double* out) {
        for (std::size_t k = lo; k < hi; ++k) {
          if (fx[k] == 0.0 && fy[k] == 0.0) continue;  // not touching
          const std::uint32_t i = list.owner[k], j = list.partner[k];
          const ImageDisplacement r = box.minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
          // sqrt, not std::hypot: its guard against overflow, which no distance or force here is
          // near, made the two calls most of this loop's time at (0.9, 1e-3) (docs/performance.md)
          const double dist = std::sqrt(r.dx * r.dx + r.dy * r.dy);
          // F_i = -f_n n + f_t t with n from i to j (docs/model.md section 4), so f_n = -F_i . n
          const double fn = -(fx[k] * r.dx + fy[k] * r.dy) / dist;
          const double mag = std::sqrt(fx[k] * fx[k] + fy[k] * fy[k]);
          out[0] += 1.0;
          out[1] += fy[k], out[2] += fy[k] * fy[k];
          out[3] += mag, out[4] += mag * mag;
          out[5] += fn, out[6] += fn * fn;
        }
      });
  const double once = sd_of(f[0], f[1], f[2]), magnitude = sd_of(f[0], f[3], f[4]), normal = sd_of(f[0], f[5], f[6]);

  // v_y relative to the mean of its layer: removes any slow transverse flow of a layer
  layers = std::max<std::size_t>(1, layers);
  const double h = box.ly() / static_cast<double>(layers);
  auto layer_of = [&](std::size_t i) { return std::min(layers - 1, static_cast<std::size_t>(std::max(0.0, p.y[i] / h))); };
  const std::vector<double> by_layer = chunked_sums(
      p.size(), kGrainChunk, 2 * layers, threads, scratch, [&](std::size_t lo, std::size_t hi, double* out) {
        for (std::size_t i = lo; i < hi; ++i) {
          const std::size_t b = layer_of(i);
          out[b] += p.vy[i];
          out[layers + b] += 1.0;
        }
      });
  const std::vector<double>& local =
      chunked_sums(p.size(), kGrainChunk, 3, threads, scratch, [&](std::size_t lo, std::size_t hi, double* out) {
        for (std::size_t i = lo; i < hi; ++i) {
          const std::size_t b = layer_of(i);
          const double u = p.vy[i] - by_layer[b] / by_layer[layers + b];
          out[0] += 1.0, out[1] += u, out[2] += u * u;
        }
      });

  return {once, magnitude, normal, sd_of(local[0], local[1], local[2])};
}

}  // namespace grainflow
