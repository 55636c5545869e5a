#include "grainflow/run/measurement_set.hpp"

#include <chrono>
#include <stdexcept>

#include "grainflow/core/input_error.hpp"

namespace grainflow {

void MeasurementSet::add(std::unique_ptr<MeasurementPart> part) {
  parts_.push_back(std::move(part));
  part_wall_.push_back(0.0);
}

nlohmann::json MeasurementSet::wall_seconds_by_part() const {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t p = 0; p < parts_.size(); ++p) out[parts_[p]->name()] = part_wall_[p];
  return out;
}

void MeasurementSet::after_step(const Simulation& sim) {
  const auto t0 = std::chrono::steady_clock::now();
  ++steps_seen_;
  if (steps_seen_ % steps_per_sample_ == 0) sample_step_.push_back(steps_seen_);
  for (std::size_t p = 0; p < parts_.size(); ++p)
    if (steps_seen_ % parts_[p]->cadence() == 0) {
      const auto tp = std::chrono::steady_clock::now();
      parts_[p]->sample(sim);
      part_wall_[p] += std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count();
    }
  wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool MeasurementSet::next_step_reads_pair_forces() const {
  for (const auto& part : parts_)
    if (part->reads_pair_forces() && (steps_seen_ + 1) % part->cadence() == 0) return true;
  return false;
}

const std::vector<double>& MeasurementSet::series(std::string_view name) const {
  for (const auto& part : parts_)
    for (const auto& [n, s] : part->series())
      if (n == name) return *s;
  throw std::out_of_range("no measurement part holds the series \"" + std::string(name) + "\"");
}

bool MeasurementSet::has_series(std::string_view name) const {
  for (const auto& part : parts_)
    for (const auto& [n, s] : part->series())
      if (n == name) return true;
  return false;
}

nlohmann::json MeasurementSet::report(std::size_t first) const {
  const SteadyWindow window{first, first < sample_step_.size() ? sample_step_[first] : steps_seen_, this};
  nlohmann::json out;
  out["observables"] = nlohmann::json::object();
  for (const auto& part : parts_) part->report(window, out);
  // every per-sample series behind a reported error, so that an estimator can be checked offline
  nlohmann::json& series = out["series"];
  series = nlohmann::json::object();
  for (const auto& part : parts_)
    for (const auto& [n, s] : part->series()) series[n] = *s;
  return out;
}

nlohmann::json MeasurementSet::state() const {
  nlohmann::json parts = nlohmann::json::object();
  for (const auto& part : parts_) parts[part->name()] = part->state();
  return {{"steps_seen", steps_seen_}, {"sample_step", sample_step_}, {"wall", wall_}, {"parts", parts}};
}

void MeasurementSet::restore(const nlohmann::json& j) {
  const nlohmann::json& parts = j.at("parts");
  for (const auto& part : parts_)
    if (!parts.contains(part->name()) && !part->can_start_late())
      throw InputError("checkpoint", std::string("holds no state of the measurement \"") + part->name() +
                                         "\", which came later: it cannot be resumed; delete it to start afresh");
  steps_seen_ = j.at("steps_seen").get<std::int64_t>();
  sample_step_ = j.at("sample_step").get<std::vector<std::int64_t>>();
  wall_ = j.at("wall").get<double>();
  for (const auto& part : parts_)
    if (parts.contains(part->name()))
      part->restore(parts.at(part->name()));
    else
      part->start_late(steps_seen_);
}

}  // namespace grainflow
