#include "grainflow/sim/preparation.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/random.hpp"
#include "grainflow/integrate/fire_quench.hpp"

namespace grainflow {

const char* to_string(GrainBody b) { return b == GrainBody::Disk ? "disk" : "sphere"; }

GrainBody grain_body_from_string(const std::string& name, const std::string& field) {
  if (name == "disk") return GrainBody::Disk;
  if (name == "sphere") return GrainBody::Sphere;
  throw InputError(field, "must be disk or sphere (got \"" + name + "\")");
}

const char* to_string(SizeLaw l) { return l == SizeLaw::UniformDiameter ? "diameter" : "area"; }

SizeLaw size_law_from_string(const std::string& name, const std::string& field) {
  if (name == "diameter") return SizeLaw::UniformDiameter;
  if (name == "area") return SizeLaw::UniformArea;
  throw InputError(field, "must be diameter or area (got \"" + name + "\")");
}

const char* to_string(SizeSampling s) { return s == SizeSampling::Quantiles ? "quantiles" : "independent"; }

SizeSampling size_sampling_from_string(const std::string& name, const std::string& field) {
  if (name == "quantiles") return SizeSampling::Quantiles;
  if (name == "independent") return SizeSampling::Independent;
  throw InputError(field, "must be \"quantiles\" or \"independent\" (got \"" + name + "\")");
}

const char* to_string(PreparationMethod m) { return m == PreparationMethod::Fire ? "fire" : "compression"; }

PreparationMethod preparation_method_from_string(const std::string& name, const std::string& field) {
  if (name == "compression") return PreparationMethod::Compression;
  if (name == "fire") return PreparationMethod::Fire;
  throw InputError(field, "must be \"compression\" or \"fire\" (got \"" + name + "\")");
}

namespace {
// the N diameters, in the order the grains are placed
std::vector<double> diameters(const PackingSpec& spec, Random& rng) {
  std::vector<double> d(spec.n);
  // the law's quantile function at x / n: uniform in d, or in d^2 (uniform in area)
  const bool by_area = spec.law == SizeLaw::UniformArea;
  const double lo = by_area ? spec.d_min * spec.d_min : spec.d_min, hi = by_area ? spec.d_max * spec.d_max : spec.d_max;
  const double n = static_cast<double>(spec.n);
  const auto quantile = [&](double x) {
    const double v = lo + (hi - lo) * x / n;
    return by_area ? std::sqrt(v) : v;
  };
  if (spec.sizes == SizeSampling::Independent) {
    for (double& v : d) v = by_area ? std::sqrt(rng.uniform(lo, hi)) : rng.uniform(lo, hi);
    return d;
  }
  for (std::size_t k = 0; k < spec.n; ++k) d[k] = quantile(static_cast<double>(k) + 0.5);
  // Fisher-Yates with the run's stream: the placement order must not be sorted by size
  for (std::size_t k = spec.n - 1; k > 0; --k) {
    const auto j = static_cast<std::size_t>(rng.next_u64() % (k + 1));
    std::swap(d[k], d[j]);
  }
  return d;
}
}  // namespace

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
  const std::vector<double> d = diameters(spec, rng);
  for (std::size_t i = 0; i < spec.n; ++i) {
    const double r = 0.5 * d[i];
    p.set_grain(i, r, density, spec.body);
    area += std::numbers::pi * r * r;
  }
  if (!(spec.aspect >= 0.01 && spec.aspect <= 100.0)) throw InputError("aspect", "must be in [0.01, 100]");
  // a cell of area sum(pi r^2) / initial_fraction with Lx / Ly = aspect
  const double side_x = std::sqrt(area / spec.initial_fraction * spec.aspect);
  const double side_y = std::sqrt(area / spec.initial_fraction / spec.aspect);
  gas.box = LeesEdwardsBox(side_x, side_y, 0.0);

  // random sequential addition on a grid of bins one largest diameter wide
  const int nbx = std::max(1, static_cast<int>(std::floor(side_x / spec.d_max)));
  const int nby = std::max(1, static_cast<int>(std::floor(side_y / spec.d_max)));
  const double wx = side_x / nbx, wy = side_y / nby;
  std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(nbx * nby));
  auto bin_x = [&](double v) { return std::min(nbx - 1, static_cast<int>(v / wx)); };
  auto bin_y = [&](double v) { return std::min(nby - 1, static_cast<int>(v / wy)); };
  for (std::size_t i = 0; i < spec.n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const double x = rng.uniform() * side_x, y = rng.uniform() * side_y;
      const int bx = bin_x(x), by = bin_y(y);
      bool free = true;
      for (int oy = -1; oy <= 1 && free; ++oy)
        for (int ox = -1; ox <= 1 && free; ++ox) {
          const int cx = (bx + ox + nbx) % nbx, cy = (by + oy + nby) % nby;
          for (std::uint32_t j : bins[static_cast<std::size_t>(cy * nbx + cx)]) {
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
        bins[static_cast<std::size_t>(by * nbx + bx)].push_back(static_cast<std::uint32_t>(i));
        placed = true;
      }
    }
    if (!placed) throw SimulationError("random sequential addition failed: initial fraction too high");
  }
  return gas;
}

namespace {
// The rotational energy of the grains on which no force and no torque acts (rattlers): a
// rattler that spins in its cage without touching keeps its spin for ever, and one did hold 97%
// of the kinetic energy of a packing at rest at P (N = 1000, K = 1e-3, n_c = 50, seed 1), which
// then never met the at-rest test and compressed for the full 2000 t_i (docs/model.md section 11).
double free_spin_energy(const Simulation& sim) {
  const Particles& p = sim.particles();
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.fx[i] == 0.0 && p.fy[i] == 0.0 && p.torque[i] == 0.0) e += 0.5 * p.omega[i] * p.omega[i] / p.inv_inertia[i];
  return e;
}
}  // namespace

double rms_net_force(const Simulation& sim) {
  const Particles& p = sim.particles();
  double f2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) f2 += p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i];
  return std::sqrt(f2 / static_cast<double>(p.size()));
}

CompressionReport compress_to_pressure(Simulation& sim, double max_time, const HealthLimits& limits,
                                       std::atomic<std::int64_t>* steps_done, PreparationMethod method) {
  const bool fire = method == PreparationMethod::Fire;
  sim.set_shear_rate(0.0);
  sim.set_control(CellControl::IsotropicXY);
  PressureControl pc = sim.params().pressure;
  // [t_i]: the gas closes at most 1/tau of its size per t_i; FIRE takes the closing's energy
  // out as it comes, so it can close twice as fast (10^4 grains from a gas at 0.4, seed 1: 24 t_i
  // at 5, 22 at 10, 21 at 3)
  pc.response_time = fire ? 5.0 : 10.0;
  sim.set_pressure_control(pc);
  const double target = sim.params().pressure.target;
  const double window = fire ? 1.0 : 2.0;  // [t_i]
  const auto window_steps = static_cast<std::int64_t>(std::ceil(window / sim.dt()));
  FireQuench quench;
  CompressionReport rep;
  const double t0 = sim.time();
  const std::int64_t s0 = sim.steps();
  while (sim.time() - t0 < max_time) {
    double sxx = 0.0, syy = 0.0;
    for (std::int64_t k = 0; k < window_steps; ++k) {
      sim.step();
      if (fire) quench.update(sim.particles_mut(), sim.params().threads);
      if (steps_done) steps_done->store(sim.steps() - s0, std::memory_order_relaxed);
      const Stress s = sim.stress();
      sxx += s.xx;
      syy += s.yy;
    }
    rep.sigma_xx_over_P = sxx / static_cast<double>(window_steps) / target;
    rep.sigma_yy_over_P = syy / static_cast<double>(window_steps) / target;
    rep.kinetic_energy_per_grain = sim.kinetic_energy() / static_cast<double>(sim.particles().size());
    rep.free_spin_energy_per_grain = free_spin_energy(sim) / static_cast<double>(sim.particles().size());
    rep.rms_force_over_Pd = rms_net_force(sim) / target;  // d = 1
    rep.fire_stops = quench.resets();
    if (const HealthCheck h = check_health(sim, limits); !h.problem.empty()) throw SimulationError(h.problem);
    const bool at_rest = fire ? rep.rms_force_over_Pd < kFireForceTolerance
                              : rep.kinetic_energy_per_grain - rep.free_spin_energy_per_grain < 1e-5;
    if (std::abs(rep.sigma_xx_over_P - 1.0) < 0.01 && std::abs(rep.sigma_yy_over_P - 1.0) < 0.01 && at_rest) {
      rep.converged = true;
      break;
    }
  }
  rep.time = sim.time() - t0;
  rep.steps = sim.steps() - s0;
  rep.solid_fraction = sim.solid_fraction();
  return rep;
}

void start_shear(Simulation& sim, double gd, double response_time, bool from_rest) {
  Particles& p = sim.particles_mut();
  const double y_mid = 0.5 * sim.box().ly();
  for (std::size_t i = 0; i < p.size() && !from_rest; ++i) {
    p.vx[i] += gd * (p.y[i] - y_mid);
    p.omega[i] += -0.5 * gd;  // the mean flow's rotation rate is -gammadot/2
  }
  sim.set_shear_rate(gd);
  PressureControl pc = sim.params().pressure;
  pc.response_time = response_time;
  sim.set_pressure_control(pc);
  sim.set_control(CellControl::NormalStressY);
  sim.refresh();
}

}  // namespace grainflow
