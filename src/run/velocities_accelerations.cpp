#include "grainflow/run/velocities_accelerations.hpp"

#include <algorithm>
#include <cmath>

#include "grainflow/run/observable_estimate.hpp"

namespace grainflow {

VelocitiesAccelerations::VelocitiesAccelerations(const Simulation& sim, const MeasurementPlan& plan)
    : plan_(plan), gd_(sim.box().shear_rate()) {}

void VelocitiesAccelerations::sample(const Simulation& sim) {
  const std::size_t c = dv_.size() / plan_.samples_per_chunk;
  if (c >= chunks_.size())
    chunks_.push_back({FineHistogram(plan_.velocity_bin), FineHistogram(plan_.acceleration_bin)});
  Chunk& ch = chunks_[c];
  const Particles& p = sim.particles();
  const std::size_t n = p.size();
  double sv = 0, svv = 0, sa = 0, saa = 0, suu = 0;
  const double y_mid = 0.5 * sim.box().ly();
  for (std::size_t i = 0; i < n; ++i) {
    const double vy = p.vy[i], ay = p.fy[i] * p.inv_mass[i];
    const double ux = p.vx[i] - gd_ * (p.y[i] - y_mid);
    sv += vy;
    svv += vy * vy;
    sa += ay;
    saa += ay * ay;
    suu += ux * ux + vy * vy;
    ch.vy.add(vy);
    ch.ay.add(ay);
  }
  const double nn = static_cast<double>(n);
  dv_.push_back(std::sqrt(std::max(0.0, svv / nn - (sv / nn) * (sv / nn))) / gd_);  // delta v / (gammadot d)
  A_.push_back(std::sqrt(std::max(0.0, saa / nn - (sa / nn) * (sa / nn))));         // delta a / (d / t_i^2)
  T_.push_back(0.5 * suu / nn);  // granular temperature per degree of freedom [(d/t_i)^2]
}

void VelocitiesAccelerations::report(const SteadyWindow& window, nlohmann::json& record) const {
  const std::size_t first = window.first;
  nlohmann::json& o = record["observables"];
  o["dv_over_gd"] = estimate(dv_, first);
  o["A"] = estimate(A_, first);
  o["da_over_dgd2"] = estimate(A_, first, 1.0 / (gd_ * gd_));
  o["granular_temperature"] = estimate(T_, first);
  // the PDFs of the chunks that lie wholly in the steady state: v_y [d/t_i], a_y [d/t_i^2]
  const std::size_t c0 = (first + plan_.samples_per_chunk - 1) / plan_.samples_per_chunk;
  Chunk all{FineHistogram(plan_.velocity_bin), FineHistogram(plan_.acceleration_bin)};
  for (std::size_t c = c0; c < chunks_.size(); ++c) {
    all.vy.merge(chunks_[c].vy);
    all.ay.merge(chunks_[c].ay);
  }
  record["pdfs"]["vy"] = {{"linear", pdf_json(all.vy.linear_pdf(100))}, {"overflow", all.vy.overflow()}};
  record["pdfs"]["ay"] = {{"linear", pdf_json(all.ay.linear_pdf(100))}, {"overflow", all.ay.overflow()}};
}

NamedSeries VelocitiesAccelerations::series() const {
  return {{"dv_over_gd", &dv_}, {"A", &A_}, {"granular_temperature", &T_}};
}

nlohmann::json VelocitiesAccelerations::state() const {
  nlohmann::json chunks = nlohmann::json::array();
  for (const Chunk& c : chunks_) chunks.push_back({{"vy", c.vy.state()}, {"ay", c.ay.state()}});
  return {{"series", {{"dv", dv_}, {"A", A_}, {"T", T_}}}, {"chunks", chunks}};
}

void VelocitiesAccelerations::restore(const nlohmann::json& j) {
  const auto& s = j.at("series");
  dv_ = s.at("dv").get<std::vector<double>>();
  A_ = s.at("A").get<std::vector<double>>();
  T_ = s.at("T").get<std::vector<double>>();
  chunks_.clear();
  for (const auto& c : j.at("chunks"))
    chunks_.push_back({FineHistogram::from_state(c.at("vy")), FineHistogram::from_state(c.at("ay"))});
}

}  // namespace grainflow
