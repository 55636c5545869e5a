#include "grainflow/integrate/fire_quench.hpp"

#include <cmath>

#include "grainflow/core/parallel.hpp"

namespace grainflow {

FireQuench::FireQuench(FireSettings settings) : settings_(settings), alpha_(settings.alpha_start) {}

bool FireQuench::update(Particles& p, int threads) {
  const std::size_t n = p.size();
  // [power, |v|^2, |F|^2]
  const std::array<double, 3> s =
      chunked_sum<3>(n, kGrainChunk, threads, partials_, [&](std::size_t lo, std::size_t hi) {
        std::array<double, 3> a{};
        for (std::size_t i = lo; i < hi; ++i) {
          a[0] += p.fx[i] * p.vx[i] + p.fy[i] * p.vy[i] + p.torque[i] * p.omega[i];
          a[1] += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
          a[2] += p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i];
        }
        return a;
      });
  const long long chunks = static_cast<long long>(chunk_count(n, kGrainChunk));
  if (!(s[0] > 0.0)) {  // uphill (or nothing moves): stop every grain
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long long c = 0; c < chunks; ++c) {
      const Block b = chunk_block(static_cast<std::size_t>(c), n, kGrainChunk);
      for (std::size_t i = b.lo; i < b.hi; ++i) p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
    }
    alpha_ = settings_.alpha_start;
    downhill_steps_ = 0;
    ++resets_;
    return true;
  }
  // v <- (1 - alpha) v + alpha |v| F/|F| (Bitzek et al., eq. 2 of the PRL's MD step)
  const double keep = 1.0 - alpha_, steer = s[2] > 0.0 ? alpha_ * std::sqrt(s[1] / s[2]) : 0.0;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long c = 0; c < chunks; ++c) {
    const Block b = chunk_block(static_cast<std::size_t>(c), n, kGrainChunk);
    for (std::size_t i = b.lo; i < b.hi; ++i) {
      p.vx[i] = keep * p.vx[i] + steer * p.fx[i];
      p.vy[i] = keep * p.vy[i] + steer * p.fy[i];
    }
  }
  if (++downhill_steps_ > settings_.n_min) alpha_ *= settings_.f_alpha;
  return false;
}

}  // namespace grainflow
