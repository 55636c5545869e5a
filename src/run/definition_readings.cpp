#include "grainflow/run/definition_readings.hpp"

#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/run/profile_layers.hpp"
#include "grainflow/sim/definition_sample.hpp"

namespace grainflow {

DefinitionReadings::DefinitionReadings(const Simulation& sim, const MeasurementPlan& plan)
    : steps_per_sample_(plan.steps_per_sample), P_(sim.params().pressure.target), gd_(sim.box().shear_rate()) {}

void DefinitionReadings::sample(const Simulation& sim) {
  const DefinitionSample alt = definition_sample(sim, kLayerBins, sums_);
  F_once_.push_back(alt.fy_once / P_);
  F_magnitude_.push_back(alt.f_magnitude / P_);
  F_normal_.push_back(alt.f_normal / P_);
  dv_local_.push_back(alt.vy_local / gd_);
}

void DefinitionReadings::report(const SteadyWindow& window, nlohmann::json& record) const {
  nlohmann::json& o = record["observables"];
  o["F_once"] = estimate(F_once_, window.first);
  o["F_magnitude"] = estimate(F_magnitude_, window.first);
  o["F_normal"] = estimate(F_normal_, window.first);
  o["dv_local_over_gd"] = estimate(dv_local_, window.first);
}

NamedSeries DefinitionReadings::series() const {
  return {
      {"F_once", &F_once_}, {"F_magnitude", &F_magnitude_}, {"F_normal", &F_normal_}, {"dv_local_over_gd", &dv_local_}};
}

nlohmann::json DefinitionReadings::state() const {
  return {{"series",
           {{"F_once", F_once_}, {"F_magnitude", F_magnitude_}, {"F_normal", F_normal_}, {"dv_local", dv_local_}}}};
}

void DefinitionReadings::restore(const nlohmann::json& j) {
  const auto& s = j.at("series");
  F_once_ = s.at("F_once").get<std::vector<double>>();
  F_magnitude_ = s.at("F_magnitude").get<std::vector<double>>();
  F_normal_ = s.at("F_normal").get<std::vector<double>>();
  dv_local_ = s.at("dv_local").get<std::vector<double>>();
}

}  // namespace grainflow
