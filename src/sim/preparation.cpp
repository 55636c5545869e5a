#include "grainflow/sim/preparation.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/random.hpp"

namespace grainflow {

RandomGas random_gas(const PackingSpec& spec, double density) {
  if (spec.n < 2) throw InputError("N", "must be >= 2 (got " + std::to_string(spec.n) + ")");
  if (!(spec.d_min > 0.0 && spec.d_max >= spec.d_min)) throw InputError("diameters", "need 0 < d_min <= d_max");
  if (!(spec.initial_fraction > 0.05 && spec.initial_fraction <= 0.5))
    throw InputError("initial-fraction", "must be in (0.05, 0.5]");
  Random rng(spec.seed);
  RandomGas gas;
  Particles& p = gas.grains;
  p.resize(spec.n);
  double area = 0.0;
  for (std::size_t i = 0; i < spec.n; ++i) {
    const double r = 0.5 * rng.uniform(spec.d_min, spec.d_max);
    p.set_disk(i, r, density);
    area += std::numbers::pi * r * r;
  }
  const double side = std::sqrt(area / spec.initial_fraction);
  gas.box = LeesEdwardsBox(side, side, 0.0);

  // random sequential addition on a grid of bins one largest diameter wide
  const int nb = std::max(1, static_cast<int>(std::floor(side / spec.d_max)));
  const double w = side / nb;
  std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(nb * nb));
  auto bin_of = [&](double v) { return std::min(nb - 1, static_cast<int>(v / w)); };
  for (std::size_t i = 0; i < spec.n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const double x = rng.uniform() * side, y = rng.uniform() * side;
      const int bx = bin_of(x), by = bin_of(y);
      bool free = true;
      for (int oy = -1; oy <= 1 && free; ++oy)
        for (int ox = -1; ox <= 1 && free; ++ox) {
          const int cx = (bx + ox + nb) % nb, cy = (by + oy + nb) % nb;
          for (std::uint32_t j : bins[static_cast<std::size_t>(cy * nb + cx)]) {
            const ImageDisplacement r = gas.box.minimum_image(p.x[j] - x, p.y[j] - y);
            const double reach = p.radius[i] + p.radius[j];
            if (r.dx * r.dx + r.dy * r.dy < reach * reach) {
              free = false;
              break;
            }
          }
        }
      if (free) {
        p.x[i] = x;
        p.y[i] = y;
        bins[static_cast<std::size_t>(by * nb + bx)].push_back(static_cast<std::uint32_t>(i));
        placed = true;
      }
    }
    if (!placed) throw SimulationError("random sequential addition failed: initial fraction too high");
  }
  return gas;
}

CompressionReport compress_to_pressure(Simulation& sim, double max_time, const HealthLimits& limits,
                                       std::atomic<std::int64_t>* steps_done) {
  sim.set_shear_rate(0.0);
  sim.set_control(CellControl::IsotropicXY);
  PressureControl pc = sim.params().pressure;
  pc.response_time = 10.0;  // [t_i]: the gas closes at most ~10% of its size per t_i
  sim.set_pressure_control(pc);
  const double target = sim.params().pressure.target;
  const double window = 2.0;  // [t_i]
  const auto window_steps = static_cast<std::int64_t>(std::ceil(window / sim.dt()));
  CompressionReport rep;
  const double t0 = sim.time();
  const std::int64_t s0 = sim.steps();
  while (sim.time() - t0 < max_time) {
    double sxx = 0.0, syy = 0.0;
    for (std::int64_t k = 0; k < window_steps; ++k) {
      sim.step();
      if (steps_done) steps_done->store(sim.steps() - s0, std::memory_order_relaxed);
      const Stress s = sim.stress();
      sxx += s.xx;
      syy += s.yy;
    }
    rep.sigma_xx_over_P = sxx / static_cast<double>(window_steps) / target;
    rep.sigma_yy_over_P = syy / static_cast<double>(window_steps) / target;
    rep.kinetic_energy_per_grain = sim.kinetic_energy() / static_cast<double>(sim.particles().size());
    if (const HealthCheck h = check_health(sim, limits); !h.problem.empty()) throw SimulationError(h.problem);
    if (std::abs(rep.sigma_xx_over_P - 1.0) < 0.01 && std::abs(rep.sigma_yy_over_P - 1.0) < 0.01 &&
        rep.kinetic_energy_per_grain < 1e-5) {
      rep.converged = true;
      break;
    }
  }
  rep.time = sim.time() - t0;
  rep.steps = sim.steps() - s0;
  rep.solid_fraction = sim.solid_fraction();
  return rep;
}

void start_shear(Simulation& sim, double gd, double response_strain) {
  Particles& p = sim.particles_mut();
  const double y_mid = 0.5 * sim.box().ly();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] += gd * (p.y[i] - y_mid);
    p.omega[i] += -0.5 * gd;  // the mean flow's rotation rate is -gammadot/2
  }
  sim.set_shear_rate(gd);
  PressureControl pc = sim.params().pressure;
  pc.response_time = response_strain / gd;  // the response time is a fixed strain
  sim.set_pressure_control(pc);
  sim.set_control(CellControl::NormalStressY);
  sim.refresh();
}

}  // namespace grainflow
