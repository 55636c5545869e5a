#pragma once
// The measurement parts of a run, sampled after every step at their cadences, saved and
// restored together (each under its name), and reported together over the steady window. It
// keeps the clock of the force samples (the steady window's unit) and the measurement's wall time.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "grainflow/run/measurement_part.hpp"

namespace grainflow {

class MeasurementSet : public SeriesLookup {
 public:
  explicit MeasurementSet(std::int64_t steps_per_sample) : steps_per_sample_(steps_per_sample) {}

  // registration: parts are sampled and reported in the order they are added
  void add(std::unique_ptr<MeasurementPart> part);

  // call after every step
  void after_step(const Simulation& sim);
  // whether a part sampled after the next step reads the pair forces
  bool next_step_reads_pair_forces() const;

  std::size_t samples() const { return sample_step_.size(); }
  std::int64_t steps_per_sample() const { return steps_per_sample_; }
  const std::vector<double>& series(std::string_view name) const override;
  bool has_series(std::string_view name) const override;
  double wall_seconds() const { return wall_; }
  // each part's sampling time in this sitting [s], by name
  nlohmann::json wall_seconds_by_part() const;

  // every part's results over the window from force sample `first`: "observables", each
  // part's blocks, and "series" (every part's per-sample series)
  nlohmann::json report(std::size_t first) const;

  // exact state for checkpoints: the clock and each part's state under its name
  nlohmann::json state() const;
  // onto a set made for the same run; a state lacking a part is refused by name
  void restore(const nlohmann::json& j);

 private:
  std::int64_t steps_per_sample_;
  std::vector<std::unique_ptr<MeasurementPart>> parts_;
  std::int64_t steps_seen_ = 0;
  std::vector<std::int64_t> sample_step_;  // step of each force sample (counted from the start)
  double wall_ = 0.0;
  std::vector<double> part_wall_;  // of this sitting (not checkpointed: a cost, not a result)
};

}  // namespace grainflow
