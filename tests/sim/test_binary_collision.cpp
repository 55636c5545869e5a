// A head-on binary collision: the clipped spring-dashpot must give the prescribed restitution
// and its analytic contact duration, whatever the masses.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>

#include "grainflow/sim/simulation.hpp"

using namespace grainflow;

namespace {
struct Outcome {
  double restitution, duration, expected_duration;
  bool ever_attractive;
};

Outcome collide(double r1, double r2, double e, double nc, GrainBody body = GrainBody::Disk,
                double single_damping_mass = 0.0, bool clipped = true, double tangential_damping = 0.0) {
  Particles p;
  p.resize(2);
  p.set_grain(0, r1, 1.0, body);
  p.set_grain(1, r2, 1.0, body);
  p.x = {8.0, 8.0 + r1 + r2 + 1e-3};
  p.y = {10.0, 10.0};
  p.vx = {0.5, -0.3};  // closing speed 0.8 along n = +x
  SimParams sp;
  sp.contact.softness = 1e-3;
  sp.contact.restitution = e;
  sp.contact.single_damping_mass = single_damping_mass;
  sp.contact.clipped = clipped;
  sp.contact.tangential_damping = tangential_damping;
  sp.contact.friction = 0.5;
  sp.steps_per_collision = nc;
  sp.control = CellControl::Fixed;
  sp.sort_every_builds = 0;  // keep grains 0 and 1 in their slots
  Simulation sim(sp, p, LeesEdwardsBox(20.0, 20.0, 0.0));
  const double v0 = sim.particles().vx[0] - sim.particles().vx[1];
  int force_steps = 0;
  bool attractive = false, touched = false;
  for (int s = 0; s < 100000; ++s) {
    sim.step();
    const double fx0 = sim.particles().fx[0];  // force on grain 0 from 1: repulsive is -x
    if (fx0 > 0.0) attractive = true;
    if (fx0 != 0.0) {  // the collision lasts while any force acts (an unclipped dashpot pulls at its end)
      ++force_steps;
      touched = true;
    } else if (touched) {
      break;
    }
  }
  const double v1 = sim.particles().vx[0] - sim.particles().vx[1];
  const double m1 = sim.particles().mass(0), m2 = sim.particles().mass(1);
  return {-v1 / v0, force_steps * sim.dt(), sim.law().contact_duration(m1 * m2 / (m1 + m2)), attractive};
}

// Two equal disks (d = 1) closing head-on at speed 1 with spins omega, and the contact law
// `contact`, in a fixed cell: the set-up of the variants' spinning collisions.
Simulation spinning_pair(std::array<double, 2> omega, const ContactSpec& contact) {
  Particles p;
  p.resize(2);
  p.set_disk(0, 0.5, 1.0);
  p.set_disk(1, 0.5, 1.0);
  p.x = {8.0, 8.0 + 1.0 + 1e-3};
  p.y = {10.0, 10.0};
  p.vx = {0.5, -0.5};
  p.omega = {omega[0], omega[1]};
  SimParams sp;
  sp.contact = contact;
  sp.contact.softness = 1e-3;
  sp.steps_per_collision = 200.0;
  sp.control = CellControl::Fixed;
  sp.sort_every_builds = 0;
  return Simulation(sp, p, LeesEdwardsBox(20.0, 20.0, 0.0));
}
}  // namespace

TEST(BinaryCollision, RestitutionIsPrescribedForEveryMassRatio) {
  for (auto [r1, r2] : {std::pair{0.5, 0.5}, {0.4, 0.6}, {0.6, 0.2}, {0.5, 0.1}}) {
    for (double e : {0.5, 0.9}) {
      const Outcome o = collide(r1, r2, e, 100.0);
      EXPECT_NEAR(o.restitution, e, 1e-3) << "radii " << r1 << ", " << r2 << " e " << e;
      EXPECT_FALSE(o.ever_attractive);
    }
  }
}

TEST(BinaryCollision, RestitutionConvergesWithTheTimeStep) {
  // velocity Verlet with the half-step velocity in the dashpot (as LAMMPS): at the default
  // n_c = 50 the error of e = 0.5 is about 0.3%, and it shrinks with finer steps
  const double err50 = std::abs(collide(0.5, 0.5, 0.5, 50.0).restitution - 0.5);
  const double err200 = std::abs(collide(0.5, 0.5, 0.5, 200.0).restitution - 0.5);
  const double err1000 = std::abs(collide(0.5, 0.5, 0.5, 1000.0).restitution - 0.5);
  EXPECT_LT(err50, 4e-3);
  EXPECT_LT(err200, err50);
  EXPECT_LT(err1000, 2e-4);
}

TEST(BinaryCollision, ContactLastsTheAnalyticDurationOfTheClippedLaw) {
  for (auto [r1, r2] : {std::pair{0.5, 0.5}, {0.4, 0.6}, {0.6, 0.2}, {0.5, 0.1}}) {
    const Outcome o = collide(r1, r2, 0.5, 1000.0);  // fine steps resolve the duration to 0.1%
    EXPECT_NEAR(o.duration / o.expected_duration, 1.0, 0.01) << "radii " << r1 << ", " << r2;
    EXPECT_NEAR(o.restitution, 0.5, 1e-3);
  }
}

TEST(BinaryCollision, ElasticCollisionReturnsTheApproachSpeed) {
  const Outcome o = collide(0.5, 0.45, 1.0, 50.0);
  EXPECT_NEAR(o.restitution, 1.0, 1e-3);
}

// An oblique, elastic, frictional collision: once the grains part, still within each other's
// list entry, the pair's force slots, its tangential spring and both grains' forces are zero
// on the very first evaluation after (the pair loop clears only pairs that touched before).
// Elastic, because then the last touching evaluation leaves a non-zero force and spring: with
// damping the clipped force has already fallen to zero and there would be nothing to clear.
TEST(BinaryCollision, APartedPairHasNoForceAndNoSpringLeft) {
  Particles p;
  p.resize(2);
  p.set_disk(0, 0.5, 1.0);
  p.set_disk(1, 0.45, 1.0);
  p.x = {8.0, 8.0 + 0.95 + 1e-3};
  p.y = {10.0, 10.3};  // off-centre: the contact slides and sticks, the spring is stretched
  p.vx = {0.5, -0.3};
  p.omega = {2.0, 0.0};
  SimParams sp;
  sp.contact.softness = 1e-3;
  sp.contact.restitution = 1.0;
  sp.contact.friction = 0.5;
  sp.steps_per_collision = 50.0;
  sp.control = CellControl::Fixed;
  sp.sort_every_builds = 0;
  Simulation sim(sp, p, LeesEdwardsBox(20.0, 20.0, 0.0));
  bool touched = false, spring_set = false, last_loaded = false;
  for (int s = 0; s < 100000; ++s) {
    sim.step();
    ASSERT_EQ(sim.pairs().pair_count(), 1u);  // the pair stays in the list throughout
    if (sim.forces().contacts > 0.0) {
      touched = true;
      spring_set = spring_set || sim.history().xi[0] != 0.0;
      last_loaded = sim.pair_fx()[0] != 0.0 && sim.history().xi[0] != 0.0;
      continue;
    }
    if (!touched) continue;
    const double dx = sim.particles().x[1] - sim.particles().x[0], dy = sim.particles().y[1] - sim.particles().y[0];
    if (std::hypot(dx, dy) <= 0.95) continue;  // an overlap with zero clipped force: not parted yet
    EXPECT_TRUE(spring_set) << "the collision never loaded the tangential spring";
    EXPECT_TRUE(last_loaded) << "the last touching evaluation left nothing to clear";
    EXPECT_EQ(sim.pair_fx()[0], 0.0);
    EXPECT_EQ(sim.pair_fy()[0], 0.0);
    EXPECT_EQ(sim.history().xi[0], 0.0);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(sim.particles().fx[i], 0.0);
      EXPECT_EQ(sim.particles().fy[i], 0.0);
      EXPECT_EQ(sim.particles().torque[i], 0.0);
    }
    return;
  }
  FAIL() << "the grains never parted";
}

// Issue 21's variant: grains with the mass and moment of a sphere still rebound with the
// prescribed restitution (the damping follows each pair's reduced mass) and last the duration
// of their own reduced mass.
TEST(BinaryCollision, SpheresMassesGiveTheirRestitutionAndDuration) {
  Particles p;
  p.resize(1);
  p.set_grain(0, 0.5, 1.0, GrainBody::Sphere);
  EXPECT_NEAR(p.mass(0), std::numbers::pi / 6.0, 1e-15);               // m = rho pi d^3 / 6 at d = 1
  EXPECT_NEAR(1.0 / p.inv_inertia[0], 0.4 * p.mass(0) * 0.25, 1e-15);  // I = (2/5) m r^2
  for (auto [r1, r2] : {std::pair{0.5, 0.5}, {0.6, 0.2}}) {
    // n_c = 1000: at 100 the phase of the first contact within a step moves e by up to 0.4%
    const Outcome sphere = collide(r1, r2, 0.5, 1000.0, GrainBody::Sphere);
    const Outcome disk = collide(r1, r2, 0.5, 1000.0);
    EXPECT_NEAR(sphere.restitution, 0.5, 1e-3) << r1 << ", " << r2;
    EXPECT_NEAR(sphere.duration, sphere.expected_duration, 0.02 * sphere.expected_duration);
    // the collision time goes as the square root of the reduced mass: spheres are lighter here
    EXPECT_LT(sphere.duration, disk.duration);
  }
}

// Issue 21's damping variant: one coefficient for every pair, that of two mean grains (d = 1).
// The mean pair still rebounds with e; a pair of d = 0.8 grains (reduced mass 0.64 of it) has
// the damping ratio 1.25 zeta and the restitution of the clipped law at that ratio.
TEST(BinaryCollision, OneDampingCoefficientForAllPairsGivesLightPairsLessRestitution) {
  const double m_mean = 0.5 * std::numbers::pi * 0.25;  // two disks of d = 1
  const Outcome mean_pair = collide(0.5, 0.5, 0.5, 1000.0, GrainBody::Disk, m_mean);
  EXPECT_NEAR(mean_pair.restitution, 0.5, 1e-3);
  const Outcome light = collide(0.4, 0.4, 0.5, 1000.0, GrainBody::Disk, m_mean);
  const double zeta = damping_ratio_for_restitution(0.5);
  EXPECT_NEAR(light.restitution, clipped_restitution(1.25 * zeta), 1e-3);
  EXPECT_LT(light.restitution, 0.47);
  EXPECT_NEAR(light.duration, light.expected_duration, 0.01 * light.expected_duration);
  // per-pair damping (the model) gives the same pair e
  EXPECT_NEAR(collide(0.4, 0.4, 0.5, 1000.0).restitution, 0.5, 1e-3);
}

// Issue 21's dashpot variant: unclipped, the dashpot pulls at the end of the collision, which
// lasts until the overlap closes (w t = pi); zeta = -ln e / sqrt(pi^2 + ln^2 e) gives e.
TEST(BinaryCollision, AnUnclippedDashpotPullsAndStillGivesItsRestitution) {
  for (double e : {0.5, 0.9}) {
    const Outcome o = collide(0.5, 0.4, e, 1000.0, GrainBody::Disk, 0.0, false);
    EXPECT_NEAR(o.restitution, e, 2e-3) << e;
    EXPECT_TRUE(o.ever_attractive);
    EXPECT_NEAR(o.duration, o.expected_duration, 0.01 * o.expected_duration);
  }
  EXPECT_NEAR(unclipped_restitution(unclipped_damping_ratio_for_restitution(0.5)), 0.5, 1e-12);
  EXPECT_NEAR(unclipped_damping_ratio_for_restitution(0.5), 0.215454, 1e-6);  // docs/model.md section 3
}

// Issue 21's tangential dashpot: a head-on collision has no sliding velocity, so it rebounds
// exactly as without; an oblique, spinning one that sticks loses more energy with it, and more
// the stronger it is.
TEST(BinaryCollision, ATangentialDashpotDampsOnlyTheSlidingMotion) {
  const Outcome head_on = collide(0.5, 0.4, 0.5, 1000.0, GrainBody::Disk, 0.0, true, 0.5);
  const Outcome model = collide(0.5, 0.4, 0.5, 1000.0);
  EXPECT_EQ(head_on.restitution, model.restitution);
  auto energy_after_oblique = [](double tangential_damping) {
    ContactSpec c;
    c.restitution = 0.9;  // the same normal dashpot each time; gamma_t is a fraction of it
    c.friction = 10.0;
    c.tangential_damping = tangential_damping;
    // a small sliding velocity, which the spring holds: the contact sticks
    Simulation sim = spinning_pair({0.2, 0.0}, c);
    bool touched = false;
    for (int s = 0; s < 100000; ++s) {
      sim.step();
      if (sim.forces().contacts > 0.0)
        touched = true;
      else if (touched)
        break;
    }
    return sim.kinetic_energy();
  };
  const double none = energy_after_oblique(0.0), some = energy_after_oblique(0.3), more = energy_after_oblique(1.0);
  EXPECT_LT(some, none);
  EXPECT_LT(more, some);
}

// Issue 21's rolling variant: two equal disks that meet counter-rotating like gears (no sliding
// velocity) keep rotating without it; with it, the rolling torques, equal and opposite, slow
// the relative rotation and leave the pair's angular momentum and the normal rebound alone.
// A checkpoint taken mid-collision carries the rolling spring: the run continues bitwise.
TEST(BinaryCollision, RollingResistanceSlowsRelativeRotationOnly) {
  struct Spun {
    double restitution, relative_spin, spin_sum;
  };
  auto collide_spinning = [](double rolling_friction, bool checkpoint) {
    ContactSpec c;
    c.restitution = 0.5;
    c.friction = 0.5;
    c.rolling_friction = rolling_friction;
    // omega_i r_i + omega_j r_j = 0: rolling, not sliding
    auto sim = std::make_unique<Simulation>(spinning_pair({0.3, -0.3}, c));
    bool touched = false, saved = false;
    for (int s = 0; s < 100000; ++s) {
      sim->step();
      if (sim->forces().contacts > 0.0) {
        touched = true;
        if (checkpoint && !saved && sim->history().roll.size() == 1 && sim->history().roll[0] != 0.0) {
          const nlohmann::json state = sim->exact_state();
          auto resumed = std::make_unique<Simulation>(spinning_pair({0.0, 0.0}, c));
          resumed->restore_exact_state(state);
          sim = std::move(resumed);
          saved = true;
        }
      } else if (touched) {
        break;
      }
    }
    const Particles& q = sim->particles();
    return Spun{-(q.vx[0] - q.vx[1]) / 1.0, q.omega[0] - q.omega[1], q.omega[0] + q.omega[1]};
  };
  const Spun free = collide_spinning(0.0, false), resisted = collide_spinning(0.1, false);
  EXPECT_NEAR(free.relative_spin, 0.6, 1e-12);  // no sliding velocity, no tangential force
  EXPECT_LT(std::abs(resisted.relative_spin), 0.6 - 0.01);
  EXPECT_NEAR(resisted.spin_sum, 0.0, 1e-12);  // equal and opposite torques
  EXPECT_NEAR(resisted.restitution, free.restitution, 1e-12);
  const Spun resumed = collide_spinning(0.1, true);
  EXPECT_EQ(resumed.relative_spin, resisted.relative_spin);
  EXPECT_EQ(resumed.restitution, resisted.restitution);
}
