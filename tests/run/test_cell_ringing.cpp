// The cell's lowest standing shear wave: a crystal rings at the period the affine shear modulus
// gives (through the engine's own contact law, tangential springs included), and a record's
// block sets a measured peak beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grainflow/run/cell_ringing.hpp"
#include "grainflow/run/psi_ringing.hpp"
#include "grainflow/sim/simulation.hpp"

using namespace grainflow;

namespace {
constexpr double kPi = std::numbers::pi;
}

TEST(CellRinging, ACrystalsShearWaveRingsAtTheAffinePeriod) {
  // a triangular crystal of equal disks, each contact overlapping by 1e-3 d, in a fixed periodic
  // cell of 24 x 28 sites; v_y = A sin(2 pi x / L_x), and each grain spinning with the continuum's
  // rotation (1/2) dv_y/dx, so that the wave starts on its acoustic branch
  const std::size_t nx = 24, ny = 28;
  const double a = 1.0 - 1e-3, row = a * std::sqrt(3.0) / 2.0;
  const double lx = static_cast<double>(nx) * a, ly = static_cast<double>(ny) * row, amplitude = 1e-3;
  Particles p;
  p.resize(nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t k = j * nx + i;
      p.set_disk(k, 0.5, 1.0);
      p.x[k] = (static_cast<double>(i) + 0.5 * static_cast<double>(j % 2)) * a;
      p.y[k] = (static_cast<double>(j) + 0.5) * row;
      p.vy[k] = amplitude * std::sin(2.0 * kPi * p.x[k] / lx);
      p.omega[k] = 0.5 * amplitude * (2.0 * kPi / lx) * std::cos(2.0 * kPi * p.x[k] / lx);
    }
  for (double kt_ratio : {0.5, 0.0}) {
    SimParams sp;
    sp.contact.softness = 1e-3;
    sp.contact.restitution = 1.0;  // no dashpot: the period, undamped
    sp.contact.friction = 10.0;    // no sliding at this amplitude
    sp.contact.kt_over_kn = kt_ratio;
    sp.control = CellControl::Fixed;
    Simulation sim(sp, p, LeesEdwardsBox(lx, ly, 0.0));
    // the mode's amplitude Q = sum v_y sin(2 pi x / L_x) goes as cos(omega t): its downward zero
    // crossings are a period apart
    auto mode = [&] {
      const Particles& q = sim.particles();
      double s = 0.0;
      for (std::size_t k = 0; k < q.size(); ++k) s += q.vy[k] * std::sin(2.0 * kPi * q.x[k] / lx);
      return s;
    };
    std::vector<double> down;
    double last = mode();
    for (int step = 1; step <= 4000 && down.size() < 4; ++step) {
      sim.step();
      const double now = mode();
      if (last > 0.0 && now <= 0.0) down.push_back(sim.dt() * (step - 1 + last / (last - now)));
      last = now;
    }
    ASSERT_EQ(down.size(), 4u) << kt_ratio;
    const double period = (down[3] - down[0]) / 3.0;
    const double predicted = lx / affine_shear_wave_speed(6.0, sim.law().kn, sim.law().kt, 1.0);
    // the lattice's dispersion at k a = 2 pi / 24 lengthens the period by about (k a)^2 / 24 =
    // 0.3%: measured 1.0033 and 1.0032 (k_t / k_n = 0.5 and 0); without the tangential springs'
    // share of G the first would be 1.22
    EXPECT_NEAR(period / predicted, 1.0, 0.01) << kt_ratio << ": " << period << " against " << predicted;
  }
}

TEST(CellRinging, ARecordsPeakIsSetBesideTheAffinePeriod) {
  // a psi that rings at 10.9 t_i, as 4x10^4 grains' at I = 0.002 did, and that record's Z and law
  nlohmann::json result;
  std::vector<double> psi(801);
  const double dt = 0.2;
  for (std::size_t k = 0; k < psi.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    psi[k] = 0.6 * std::exp(-t / 5.0) + 0.4 * std::exp(-t / 40.0) * std::cos(2.0 * kPi * t / 10.9);
  }
  result["psi"] = {{"psi", psi}, {"dt", dt}};
  result["observables"]["Z"]["value"] = 2.93;
  result["derived"] = {{"kn", 1000.0}, {"kt", 500.0}, {"rho", 1.0}};
  const nlohmann::json r = cell_ringing(result, 198.9);
  ASSERT_TRUE(r["found"].get<bool>());
  EXPECT_EQ(r["from"], "psi curve");
  EXPECT_TRUE(r["period_stderr"].is_null());  // a curve alone has no groups
  const double c_t = std::sqrt(2.93 * 1500.0 / (4.0 * kPi));
  EXPECT_NEAR(r["affine_shear_speed"].get<double>(), c_t, 1e-12);
  EXPECT_NEAR(r["affine_shear_period"].get<double>(), 198.9 / c_t, 1e-9);
  EXPECT_NEAR(r["period"].get<double>(), 10.9, 0.2);
  EXPECT_NEAR(r["period_over_affine"].get<double>(), r["period"].get<double>() / (198.9 / c_t), 1e-12);
  // the curve is exact, so the fit gives back its ring
  EXPECT_NEAR(r["weight"].get<double>(), 0.4, 1e-4);
  EXPECT_NEAR(r["lifetime"].get<double>(), 40.0, 0.05);
  EXPECT_NEAR(r["quality"].get<double>(), kPi * 40.0 / 10.9, 0.02);
  EXPECT_TRUE(r["window_short"].get<bool>());  // the fit's 10 periods, 109 t_i, hold 2.7 of its lifetimes
  // a record's own block is read as it is, where the fit made it; one read by the spectral area
  // alone (before 2026-12-25) is fitted again from the curve
  nlohmann::json with_block = result;
  with_block["cell_ringing"] = {{"found", false}, {"from", "psi.ringing"}, {"method_version", kRingingMethodVersion}};
  EXPECT_EQ(record_cell_ringing(with_block)["found"], false);
  with_block["cell_ringing"] = {{"found", false}, {"from", "psi.ringing"}};
  EXPECT_EQ(record_cell_ringing(with_block)["found"], true);
  // no psi at all
  EXPECT_EQ(cell_ringing(nlohmann::json::object(), 100.0)["found"], false);
}

TEST(CellRinging, AnOlderRecordGetsItFromItsCurveAndItsVelocityFieldsCell) {
  // a record from before the block: psi's curve, the field's grid and cell, no Z
  nlohmann::json result;
  std::vector<double> psi(801);
  for (std::size_t k = 0; k < psi.size(); ++k) {
    const double t = static_cast<double>(k) * 0.2;
    psi[k] = 0.6 * std::exp(-t / 5.0) + 0.4 * std::exp(-t / 40.0) * std::cos(2.0 * kPi * t / 10.9);
  }
  result["psi"] = {{"psi", psi}, {"dt", 0.2}};
  result["velocity_field"] = {{"grid", {99, 99}}, {"cell", {2.0, 2.0}}};
  result["derived"] = {{"kn", 1000.0}, {"kt", 500.0}, {"rho", 1.0}};
  nlohmann::json r = record_cell_ringing(result);
  ASSERT_TRUE(r["found"].get<bool>());
  EXPECT_EQ(r["from"], "psi curve");
  EXPECT_TRUE(r["affine_shear_period"].is_null());  // no Z: no prediction, the peak still read
  EXPECT_NEAR(r["period"].get<double>(), 10.9, 0.05);
  result["observables"]["Z"]["value"] = 2.93;
  r = record_cell_ringing(result);
  EXPECT_NEAR(r["affine_shear_period"].get<double>(), 198.0 / affine_shear_wave_speed(2.93, 1000.0, 500.0, 1.0), 1e-9);
  // a curve cut by a NaN (written as null) is read up to it; a psi without dt has no peak
  result["psi"]["psi"][400] = nullptr;
  EXPECT_TRUE(record_cell_ringing(result)["found"].get<bool>());
  result["psi"].erase("dt");
  EXPECT_FALSE(record_cell_ringing(result)["found"].get<bool>());
}
