#include "grainflow/run/velocity_field.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "grainflow/measure/exponential_tail.hpp"
#include "grainflow/measure/velocity_field.hpp"
#include "grainflow/run/finite_size.hpp"
#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/sim/measurement_threads.hpp"

namespace grainflow {

namespace {

void add_to(std::vector<double>& a, const std::vector<double>& b) {
  a.resize(std::max(a.size(), b.size()), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) a[i] += b[i];
}

}  // namespace

VelocityField::VelocityField(const Simulation& sim, const MeasurementPlan& plan)
    : steps_per_sample_(plan.steps_per_sample),
      gd_(sim.box().shear_rate()),
      lx_(sim.box().lx()),
      ly0_(sim.box().ly()),
      nx_(field_cells(sim.box().lx())),
      ny_(field_cells(sim.box().ly())),
      shells_(nx_ + ny_) {}

void VelocityField::start_late(std::int64_t steps_seen) {
  LateStartingPart::start_late(steps_seen);
  steps_seen_ = steps_seen / cadence() * cadence();  // the last multiple of the cadence: sample() adds one
}

void VelocityField::sample(const Simulation& sim) {
  steps_seen_ += cadence();
  const Particles& p = sim.particles();
  const LeesEdwardsBox& box = sim.box();
  ux_.resize(p.size());
  uy_.resize(p.size());
  const double y_mid = 0.5 * box.ly();
  const auto n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static) num_threads(measurement_threads(sim))
  for (long long i = 0; i < n; ++i) {
    ux_[i] = p.vx[i] - gd_ * (p.y[i] - y_mid);
    uy_[i] = p.vy[i];
  }
  const FieldSample f{p.x.data(), p.y.data(), ux_.data(), uy_.data(), p.size(), box.lx(), box.ly(), box.shift()};
  if (groups_.empty() || groups_.back().samples == kGroupSamples) {
    groups_.push_back({});
    groups_.back().first_step = steps_seen_;
  }
  Group& g = groups_.back();
  const FieldCorrelations c = field_correlations(f, nx_, ny_, measurement_threads(sim), scratch_);
  add_to(g.cyy_x, c.cyy_x), add_to(g.cyy_x_count, c.cyy_x_count);
  add_to(g.cxx_y, c.cxx_y), add_to(g.cxx_y_count, c.cxx_y_count);
  add_to(g.energy, energy_shells(f, nx_, ny_, shells_, scratch_));
  ++g.samples;
}

VelocityField::Group VelocityField::sum_of(const std::vector<const Group*>& groups) const {
  Group s;
  for (const Group* g : groups) {
    add_to(s.cyy_x, g->cyy_x), add_to(s.cyy_x_count, g->cyy_x_count);
    add_to(s.cxx_y, g->cxx_y), add_to(s.cxx_y_count, g->cxx_y_count);
    add_to(s.energy, g->energy);
    s.samples += g->samples;
  }
  return s;
}

VelocityField::Readings VelocityField::read(const Group& g) const {
  Readings r;
  auto normalised = [](const std::vector<double>& sum, const std::vector<double>& count) {
    std::vector<double> c(sum.size(), NAN);
    for (std::size_t l = 0; l < sum.size(); ++l)
      if (count[l] > 0.0) c[l] = sum[l] / count[l];
    const double c0 = c.empty() ? NAN : c[0];
    for (double& x : c) x /= c0;
    return c;
  };
  r.cyy = normalised(g.cyy_x, g.cyy_x_count);
  r.cxx = normalised(g.cxx_y, g.cxx_y_count);
  const double hx = lx_ / static_cast<double>(nx_);
  // our reading of the vortex size (docs/model.md section 16): where the transverse velocity's
  // correlation along the flow, C_yy(x), is lowest, the distance to the counter-flowing side of
  // a vortex; at the half-width when the cell holds no whole vortex
  r.ell = lowest_point(r.cyy, hx);
  r.at_half_width = !r.cyy.empty() && r.ell == hx * static_cast<double>(r.cyy.size() - 1);
  r.zero = first_zero(r.cyy, hx);
  // the fluctuation energy (every shell but k = 0) and the share of the longest wavelengths
  double total = 0.0;
  for (std::size_t s = 1; s < g.energy.size(); ++s) total += g.energy[s];
  r.long_wave_share = g.energy.size() > 1 && total > 0.0 ? g.energy[1] / total : NAN;
  r.long_wave_slope = long_wave_slope(g.energy);
  return r;
}

void VelocityField::report(const SteadyWindow& window, nlohmann::json& record) const {
  nlohmann::json& o = record["observables"];
  std::vector<const Group*> steady;
  for (const Group& g : groups_)
    if (g.first_step >= window.first_step && g.samples == kGroupSamples) steady.push_back(&g);
  if (!covers(window) || steady.empty()) {
    for (const char* k : {"vortex_size", "C_yy_first_zero", "long_wave_share", "long_wave_slope"})
      o[k] = covers(window) ? nlohmann::json{{"value", nullptr}, {"stderr", nullptr}, {"n_eff", 0}, {"reliable", false}}
                            : not_measured();
    record["velocity_field"] = {{"samples", 0}};
    record["finite_size"] = finite_size_verdict(o, lx_, ly0_);
    return;
  }
  const Readings all = read(sum_of(steady));
  // the delete-one-group jackknife of each reading
  std::vector<double> ell, zero, share, slope;
  for (std::size_t leave = 0; leave < steady.size() && steady.size() > 1; ++leave) {
    std::vector<const Group*> rest;
    for (std::size_t g = 0; g < steady.size(); ++g)
      if (g != leave) rest.push_back(steady[g]);
    const Readings r = read(sum_of(rest));
    ell.push_back(r.ell), zero.push_back(r.zero), share.push_back(r.long_wave_share);
    slope.push_back(r.long_wave_slope);
  }
  const auto observable = [&](double value, const std::vector<double>& loo) {
    const bool whole =
        std::isfinite(value) && std::all_of(loo.begin(), loo.end(), [](double v) { return std::isfinite(v); });
    const double se = whole && loo.size() >= 2 ? jackknife_stderr(loo) : NAN;
    return nlohmann::json{{"value", or_null(value)},
                          {"stderr", or_null(se)},
                          {"n_eff", steady.size()},
                          {"reliable", whole && steady.size() >= 8},
                          {"method", "delete-one-group jackknife over groups of 8 field samples"}};
  };
  o["vortex_size"] = observable(all.ell, ell);
  if (all.at_half_width) {  // a bound, not a measurement: no error bar (every replica sits there too)
    o["vortex_size"]["stderr"] = nullptr;
    o["vortex_size"]["reliable"] = false;
    o["vortex_size"]["bound"] = "C_yy is lowest at half the cell: the vortex size is at least this";
  }
  o["C_yy_first_zero"] = observable(all.zero, zero);
  // a length read off the curve (where it crosses zero, where it is lowest) is not a smooth
  // function of the samples, and its jackknife error came out too small against the seeds'
  // scatter, where the share's held (the figures: docs/model.md section 16, from
  // tools/error_calibration.py on results/size-study)
  for (const char* length : {"vortex_size", "C_yy_first_zero"})
    if (o[length]["stderr"].is_number()) {
      o[length]["reliable"] = false;
      o[length]["approximate_because"] =
          "a length read off C_yy: its jackknife error is 1.3-2.1x too small against seed scatter "
          "(results/size-study/README.md)";
    }
  o["long_wave_share"] = observable(all.long_wave_share, share);
  o["long_wave_slope"] = observable(all.long_wave_slope, slope);
  const Group s = sum_of(steady);
  const double hx = lx_ / static_cast<double>(nx_), hy = ly0_ / static_cast<double>(ny_);
  std::vector<double> lag_x(all.cyy.size()), lag_y(all.cxx.size()), k(s.energy.size()), e(s.energy.size());
  for (std::size_t l = 0; l < lag_x.size(); ++l) lag_x[l] = static_cast<double>(l) * hx;
  for (std::size_t l = 0; l < lag_y.size(); ++l) lag_y[l] = static_cast<double>(l) * hy;
  const double dk = 2.0 * std::numbers::pi / std::max(lx_, ly0_);
  for (std::size_t b = 0; b < k.size(); ++b)
    k[b] = static_cast<double>(b) * dk, e[b] = s.energy[b] / static_cast<double>(s.samples);
  record["velocity_field"] = {
      {"grid", {nx_, ny_}},
      {"cell", {hx, hy}},
      {"samples", s.samples},
      {"groups", steady.size()},
      {"x", lag_x},
      {"C_yy_along_x", all.cyy},
      {"y", lag_y},
      {"C_xx_along_y", all.cxx},
      {"k", k},
      {"E_k", e},
      {"ell_over_Lx", or_null(all.ell / lx_)},
      {"vortex_size_at_half_width", all.at_half_width},
      {"ell_over_Ly", or_null(all.ell / ly0_)},
      {"reading",
       "u = v - gammadot (y - Ly/2) e_x, cell means on the grid; vortex_size: where C_yy along x is lowest "
       "below zero, over lags up to half the cell (at the half-width: the cell holds no whole vortex); E_k: shells of "
       "|k| of width 2 pi / max(Lx, Ly), "
       "the sheared frame's modes; long_wave_share: shell 1 over every shell but k = 0; long_wave_slope: d ln E / "
       "d ln k over shells 1-4"}};
  record["finite_size"] = finite_size_verdict(o, lx_, ly0_);
}

nlohmann::json VelocityField::state() const {
  nlohmann::json groups = nlohmann::json::array();
  for (const Group& g : groups_)
    groups.push_back({{"first_step", g.first_step},
                      {"samples", g.samples},
                      {"cyy_x", g.cyy_x},
                      {"cyy_x_count", g.cyy_x_count},
                      {"cxx_y", g.cxx_y},
                      {"cxx_y_count", g.cxx_y_count},
                      {"energy", g.energy}});
  // the grid is the run's, fixed at its start (L_y moves: a grid made from a resumed cell's height could differ)
  return {{"started_at_step", started_at_step_},
          {"steps_seen", steps_seen_},
          {"grid", {nx_, ny_}},
          {"ly0", ly0_},
          {"groups", groups}};
}

void VelocityField::restore(const nlohmann::json& j) {
  started_at_step_ = j.at("started_at_step").get<std::int64_t>();
  steps_seen_ = j.at("steps_seen").get<std::int64_t>();
  nx_ = j.at("grid")[0].get<std::size_t>();
  ny_ = j.at("grid")[1].get<std::size_t>();
  shells_ = nx_ + ny_;
  ly0_ = j.at("ly0").get<double>();
  groups_.clear();
  for (const auto& g : j.at("groups"))
    groups_.push_back({g.at("first_step").get<std::int64_t>(), g.at("samples").get<std::size_t>(),
                       g.at("cyy_x").get<std::vector<double>>(), g.at("cyy_x_count").get<std::vector<double>>(),
                       g.at("cxx_y").get<std::vector<double>>(), g.at("cxx_y_count").get<std::vector<double>>(),
                       g.at("energy").get<std::vector<double>>()});
}

}  // namespace grainflow
