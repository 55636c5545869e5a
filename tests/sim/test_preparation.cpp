// Preparation: the random gas has the asked aspect ratio, and the compression keeps it; the
// start of shear adds the affine profile, or leaves the grains at rest; the diameters are the
// asked sample of the uniform law.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "grainflow/core/input_error.hpp"
#include "grainflow/integrate/fire_quench.hpp"
#include "grainflow/run/shear_run.hpp"
#include "grainflow/sim/preparation.hpp"
#include "grainflow/sim/state_io.hpp"

using namespace grainflow;

namespace {
std::vector<double> diameters_of(const RandomGas& gas) {
  std::vector<double> d;
  for (std::size_t i = 0; i < gas.grains.size(); ++i) d.push_back(2.0 * gas.grains.radius[i]);
  return d;
}
double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
}  // namespace

TEST(Preparation, QuantileSizesAreTheMidpointQuantilesInARandomOrder) {
  PackingSpec spec;
  spec.n = 500;
  spec.seed = 3;
  const std::vector<double> d = diameters_of(random_gas(spec, 1.0));
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < spec.n; ++k)
    EXPECT_NEAR(sorted[k], 0.8 + 0.4 * (static_cast<double>(k) + 0.5) / 500.0, 1e-12);
  EXPECT_NE(d, sorted);  // placed in a random order, not by size
  EXPECT_NEAR(mean(d), 1.0, 1e-12);
}

TEST(Preparation, QuantileSizesAreTheSameSetForEverySeed) {
  PackingSpec a, b;
  a.n = b.n = 300;
  a.seed = 1;
  b.seed = 2;
  std::vector<double> da = diameters_of(random_gas(a, 1.0)), db = diameters_of(random_gas(b, 1.0));
  EXPECT_NE(da, db);
  std::sort(da.begin(), da.end());
  std::sort(db.begin(), db.end());
  EXPECT_EQ(da, db);
}

TEST(Preparation, IndependentSizesScatterBetweenSeedsAsTheirSampleMeanShould) {
  // i.i.d. uniform on [0.8, 1.2]: the sample mean of N = 1000 scatters by 0.4 / sqrt(12 N)
  PackingSpec spec;
  spec.n = 1000;
  spec.sizes = SizeSampling::Independent;
  std::vector<double> means;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    spec.seed = seed;
    means.push_back(mean(diameters_of(random_gas(spec, 1.0))));
  }
  const double m = mean(means);
  double var = 0.0;
  for (double x : means) var += (x - m) * (x - m);
  const double sd = std::sqrt(var / 39.0), expected = 0.4 / std::sqrt(12.0 * 1000.0);
  EXPECT_GT(sd, 0.7 * expected);
  EXPECT_LT(sd, 1.3 * expected);
}

TEST(Preparation, AnUnknownSizeSamplingIsRefusedByName) {
  EXPECT_EQ(size_sampling_from_string("quantiles", "--size-sampling"), SizeSampling::Quantiles);
  EXPECT_EQ(size_sampling_from_string("independent", "--size-sampling"), SizeSampling::Independent);
  try {
    size_sampling_from_string("iid", "--size-sampling");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--size-sampling"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("quantiles"), std::string::npos);
  }
}

TEST(Preparation, TheGasAndThePackingHaveTheAskedAspectRatio) {
  for (double aspect : {0.5, 1.0, 3.0}) {
    ShearRunSpec s;
    s.n = 600;
    s.aspect = aspect;
    s.inertial_number = 0.1;
    nlohmann::json prep;
    auto sim = prepare_shear(s, prep);
    const double ratio = sim->box().lx() / sim->box().ly();
    EXPECT_NEAR(ratio / aspect, 1.0, 0.05) << "aspect " << aspect;  // each side held at P separately
    for (std::size_t i = 0; i < sim->particles().size(); ++i)
      ASSERT_TRUE(sim->box().contains(sim->particles().x[i], sim->particles().y[i]));
  }
}

TEST(Preparation, AnElongatedCellNeedsMoreGrainsForTheListReach) {
  ShearRunSpec s;
  const std::size_t square = smallest_grain_count(s);
  // the shorter side is sqrt(area / 4): four times the grains
  for (double aspect : {4.0, 0.25}) {
    s.aspect = aspect;
    EXPECT_GE(smallest_grain_count(s), 4 * (square - 1)) << aspect;
    EXPECT_LE(smallest_grain_count(s), 4 * square) << aspect;
  }
  s.aspect = 20.0;
  EXPECT_THROW(s.validate(), InputError);
}

TEST(Preparation, ShearStartsFromTheAffineProfileOrFromRest) {
  ShearRunSpec s;
  s.n = 300;
  s.inertial_number = 0.2;
  nlohmann::json prep;
  auto affine = prepare_shear(s, prep);
  s.start_from_rest = true;
  auto rest = prepare_shear(s, prep);
  // the same packing: the two differ by the affine profile and the mean rotation exactly
  const Particles &a = affine->particles(), &r = rest->particles();
  ASSERT_EQ(a.y, r.y);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.vx[i] - r.vx[i], 0.2 * (a.y[i] - 0.5 * affine->box().ly()), 1e-12);
    EXPECT_NEAR(a.omega[i] - r.omega[i], -0.1, 1e-12);
    EXPECT_EQ(a.vy[i], r.vy[i]);
  }
  EXPECT_EQ(rest->box().shear_rate(), 0.2);  // the images move either way
}

TEST(Preparation, DiagnosticOptionsEnterTheRecordKeyOnlyWhenSet) {
  ShearRunSpec s;
  const nlohmann::json plain = run_parameters(s);
  EXPECT_FALSE(plain.contains("aspect"));
  EXPECT_FALSE(plain.contains("start_from_rest"));
  EXPECT_FALSE(plain.contains("positions_only_rescale"));
  s.aspect = 2.0;
  s.start_from_rest = true;
  s.positions_only_rescale = true;
  const nlohmann::json set = run_parameters(s);
  EXPECT_EQ(set["aspect"], 2.0);
  EXPECT_EQ(set["start_from_rest"], true);
  EXPECT_EQ(set["positions_only_rescale"], true);
}

// Issue 19: a rattler that spins without touching anything keeps its spin for ever; the
// compression's at-rest test leaves that spin out, or it never ends (seed 1 at N = 1000,
// K = 1e-3, n_c = 50 compressed for the full 2000 t_i with one such grain holding 97% of the
// kinetic energy).
TEST(Preparation, ASpinningRattlerDoesNotKeepTheCompressionGoing) {
  PackingSpec spec;
  spec.n = 400;
  spec.seed = 3;
  RandomGas gas = random_gas(spec, 1.0);
  SimParams params;
  Simulation sim(params, std::move(gas.grains), gas.box);
  ASSERT_TRUE(compress_to_pressure(sim, 500.0).converged);
  const Particles& p = sim.particles();
  std::size_t rattler = p.size();
  for (std::size_t i = 0; i < p.size() && rattler == p.size(); ++i)
    if (p.fx[i] == 0.0 && p.fy[i] == 0.0 && p.torque[i] == 0.0) rattler = i;
  ASSERT_LT(rattler, p.size()) << "this packing has no rattler: pick another seed";
  // a spin whose energy alone is 20 times the at-rest threshold of 1e-5 P d^2 a grain
  const double spin = std::sqrt(2.0 * 20.0 * 1e-5 * static_cast<double>(p.size()) * p.inv_inertia[rattler]);
  sim.particles_mut().omega[rattler] = spin;
  const std::uint32_t id = p.id[rattler];  // grains are re-sorted at list builds: found by id after
  const CompressionReport rep = compress_to_pressure(sim, 20.0);
  EXPECT_TRUE(rep.converged) << "kinetic energy " << rep.kinetic_energy_per_grain;
  EXPECT_LE(rep.time, 4.1);                              // the first two windows of 2 t_i
  EXPECT_GT(rep.kinetic_energy_per_grain, 10.0 * 1e-5);  // the spin is still there, and counted out
  // the spin counted out is the rattler's at the end: it may brush a neighbour on the way and
  // lose some (2.7% in the trajectory of the unoptimised sanitizer build, 2026-12-25)
  const Particles& q = sim.particles();
  const std::size_t at = static_cast<std::size_t>(std::find(q.id.begin(), q.id.end(), id) - q.id.begin());
  ASSERT_LT(at, q.size());
  const double left = 0.5 * q.omega[at] * q.omega[at] / q.inv_inertia[at] / static_cast<double>(q.size());
  EXPECT_GT(left, 15.0 * 1e-5);
  EXPECT_NEAR(rep.free_spin_energy_per_grain, left, 1e-6);
}

// Issue 21's grain-body variant: the packing's grains carry a sphere's mass and moment, a saved
// state keeps them, the time step follows the lighter smallest grain, and the record keys it.
TEST(Preparation, SphereGrainsKeepTheirMassAndMomentThroughASavedState) {
  PackingSpec spec;
  spec.n = 50;
  spec.body = GrainBody::Sphere;
  RandomGas gas = random_gas(spec, 1.0);
  const Particles& p = gas.grains;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    EXPECT_NEAR(p.mass(i), 4.0 / 3.0 * std::numbers::pi * r * r * r, 1e-14);
    EXPECT_NEAR(p.inv_inertia[i] * 0.4 * p.mass(i) * r * r, 1.0, 1e-14);
  }
  SimParams params;
  Simulation sim(params, gas.grains, gas.box);
  const SavedState back = state_from_json(state_to_json(sim, {}), "test");
  EXPECT_EQ(back.grains.inv_inertia, sim.particles().inv_inertia);
  EXPECT_EQ(back.grains.inv_mass, sim.particles().inv_mass);

  ShearRunSpec disk, sphere;
  sphere.grain_body = GrainBody::Sphere;
  // t_c ~ sqrt(m) for the smallest pair (d = 0.8): sqrt((pi 0.8^3 / 6) / (pi 0.8^2 / 4)) = sqrt(0.5333)
  EXPECT_NEAR(smallest_pair_collision_time(sphere) / smallest_pair_collision_time(disk), std::sqrt(0.8 * 2.0 / 3.0),
              1e-12);
  EXPECT_FALSE(run_parameters(disk).contains("grain_body"));  // the standard model's keys are unchanged
  EXPECT_EQ(run_parameters(sphere)["grain_body"], "sphere");
  try {
    grain_body_from_string("cube", "--grain-body");
    ADD_FAILURE() << "a cube was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disk or sphere"), std::string::npos) << e.what();
  }
}

// Issue 21's size-law variant: d^2 uniform on the same range; the mean diameter is then
// (1 + w^2/3) d, exactly in the limit of many grains. The model's law is left bitwise as it was.
TEST(Preparation, SizesUniformInAreaAreTheQuantilesOfDSquared) {
  PackingSpec spec;
  spec.n = 400;
  spec.law = SizeLaw::UniformArea;
  std::vector<double> d = diameters_of(random_gas(spec, 1.0));
  std::sort(d.begin(), d.end());
  for (std::size_t k = 0; k < spec.n; ++k)
    EXPECT_NEAR(d[k] * d[k], 0.64 + (1.44 - 0.64) * (static_cast<double>(k) + 0.5) / 400.0, 1e-12);
  EXPECT_NEAR(mean(d), 1.0 + 0.04 / 3.0, 1e-5);
  PackingSpec by_diameter;
  by_diameter.n = 400;
  std::vector<double> u = diameters_of(random_gas(by_diameter, 1.0));
  std::sort(u.begin(), u.end());
  const double span = by_diameter.d_max - by_diameter.d_min;
  for (std::size_t k = 0; k < 400; ++k)
    EXPECT_EQ(u[k], by_diameter.d_min + span * (static_cast<double>(k) + 0.5) / 400.0);  // bitwise
  ShearRunSpec s;
  EXPECT_FALSE(run_parameters(s).contains("size_law"));
  s.size_law = SizeLaw::UniformArea;
  EXPECT_EQ(run_parameters(s)["size_law"], "area");
}

// Issue 32's preparation: FIRE ends at mechanical equilibrium at P (the rms net force on a
// grain below kFireForceTolerance P d), in fewer steps than the compression method, and the
// record keys it.
TEST(Preparation, FireBringsThePackingToRestAtPInFewerStepsThanTheCompression) {
  PackingSpec spec;
  spec.n = 1000;
  spec.seed = 2;
  SimParams params;
  params.contact.restitution = kPreparationRestitution;
  RandomGas gas = random_gas(spec, 1.0);
  Simulation md(params, gas.grains, gas.box);
  const CompressionReport old = compress_to_pressure(md, 500.0);
  params.steps_per_collision = kFireStepsPerCollision;
  Simulation fired(params, std::move(gas.grains), gas.box);
  const CompressionReport rep = compress_to_pressure(fired, 500.0, {}, nullptr, PreparationMethod::Fire);
  ASSERT_TRUE(old.converged && rep.converged);
  EXPECT_NEAR(rep.sigma_xx_over_P, 1.0, 0.01);
  EXPECT_NEAR(rep.sigma_yy_over_P, 1.0, 0.01);
  EXPECT_LT(rep.rms_force_over_Pd, kFireForceTolerance);
  EXPECT_GT(rep.fire_stops, 0);
  EXPECT_LT(rep.steps, old.steps / 2) << "FIRE " << rep.steps << " steps, compression " << old.steps;
  EXPECT_GT(rep.solid_fraction, 0.75);  // jammed: the frictional packing at K = 1e-3 is near 0.79
  ShearRunSpec s;                       // FIRE is the default, and says so in the key
  EXPECT_EQ(run_parameters(s)["preparation"], "fire");
  EXPECT_EQ(packing_key(s)["preparation"], "fire");
  s.preparation = PreparationMethod::Compression;
  EXPECT_FALSE(run_parameters(s).contains("preparation"));  // the records made before FIRE keep their keys
  EXPECT_FALSE(packing_key(s).contains("preparation"));
  EXPECT_THROW(preparation_method_from_string("quench", "--preparation"), InputError);
}

// Why FIRE, and not the dashpots alone, makes a large cell's preparation short: a dashpot
// acts on relative velocities, so it damps a wave the less the longer the wave, while FIRE's
// uphill stops take any wave out within a period. The cell's longest transverse wave is set on
// a packing at rest at P, in a cell of 2000 grains and one twice as wide; its amplitude is the
// velocity field's projection on it, so the packing's own creep (incoherent) does not count.
TEST(Preparation, FireTakesOutTheLongWavesThatTheDashpotsDampTheLessTheLongerTheyAre) {
  SimParams params;
  params.contact.restitution = kPreparationRestitution;
  params.steps_per_collision = kFireStepsPerCollision;
  // the largest amplitude of v_x = a sin(2 pi y / L_y) over t in [5, 10] t_i, over a(0)
  auto amplitude_left = [&](std::size_t n, bool fire, unsigned seed) {
    PackingSpec spec;
    spec.n = n;
    spec.seed = seed;
    RandomGas gas = random_gas(spec, 1.0);
    Simulation sim(params, std::move(gas.grains), gas.box);
    EXPECT_TRUE(compress_to_pressure(sim, 500.0, {}, nullptr, PreparationMethod::Fire).converged);
    sim.set_control(CellControl::Fixed);
    const double k = 2.0 * std::numbers::pi / sim.box().ly(), a0 = 0.05;  // [d/t_i]
    Particles& p = sim.particles_mut();
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vx[i] = a0 * std::sin(k * p.y[i]);
      p.vy[i] = p.omega[i] = 0.0;
    }
    auto projection = [&] {
      const Particles& q = sim.particles();
      double num = 0.0, den = 0.0;
      for (std::size_t i = 0; i < q.size(); ++i) {
        const double w = std::sin(k * q.y[i]);
        num += q.mass(i) * q.vx[i] * w;
        den += q.mass(i) * w * w;
      }
      return num / den;
    };
    FireQuench quench;
    double most = 0.0;
    for (const double t0 = sim.time(); sim.time() - t0 < 10.0;) {
      sim.step();
      if (fire) quench.update(sim.particles_mut(), 1);
      if (sim.time() - t0 > 5.0) most = std::max(most, std::abs(projection()));
    }
    return most / a0;
  };
  // under the dashpots, the mean of three packings: one packing's amplitude depends on it
  // (0.03-0.28 at L and 0.20-0.48 at 2 L over seeds 1-6, and one seed in six was below 1.4x)
  double short_wave = 0.0, long_wave = 0.0;
  for (unsigned seed : {1u, 2u, 3u}) {
    short_wave += amplitude_left(2000, false, seed) / 3.0;
    long_wave += amplitude_left(8000, false, seed) / 3.0;
  }
  const double short_fire = amplitude_left(2000, true, 4), long_fire = amplitude_left(8000, true, 4);
  EXPECT_GT(long_wave, 1.4 * short_wave) << "dashpots: " << short_wave << " at L, " << long_wave << " at 2 L";
  EXPECT_LT(short_fire, 0.1);
  EXPECT_LT(long_fire, 0.1);
  RecordProperty("dashpots_L", std::to_string(short_wave));  // in --gtest_output=json, for docs/model.md
  RecordProperty("dashpots_2L", std::to_string(long_wave));
  RecordProperty("fire_L", std::to_string(short_fire));
  RecordProperty("fire_2L", std::to_string(long_fire));
}
