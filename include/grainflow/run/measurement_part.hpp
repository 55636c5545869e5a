#pragma once
// One measurement of a run, as LAMMPS's and HOOMD-blue's computes are: it samples a read-only
// simulation at its own cadence, saves and restores its exact state (checkpoints), and reports
// its results over the steady window, which is found only at the end of the run. A new
// measurement is a new part and one registration line (run/paper_measurements.cpp).
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "grainflow/sim/simulation.hpp"

namespace grainflow {

// Per-sample series of every part of a run, by their names in the record's "series" block.
class SeriesLookup {
 public:
  virtual ~SeriesLookup() = default;
  // the series called `name`; throws std::out_of_range naming it if no part holds one
  virtual const std::vector<double>& series(std::string_view name) const = 0;
  // whether a part holds the series `name` (one that only some runs measure)
  virtual bool has_series(std::string_view name) const = 0;
};

// The samples a report covers: the steady window from force sample `first` to the end.
struct SteadyWindow {
  std::size_t first = 0;  // first steady force sample
  std::int64_t first_step =
      0;  // its step (counted from the start of the measurement): for parts with a cadence of their own
  const SeriesLookup* all = nullptr;  // every part's series
};

using NamedSeries = std::vector<std::pair<std::string, const std::vector<double>*>>;

class MeasurementPart {
 public:
  virtual ~MeasurementPart() = default;
  // the key of its state in a checkpoint
  virtual const char* name() const = 0;
  // sample() is called after every cadence()-th step
  virtual std::int64_t cadence() const = 0;
  virtual void sample(const Simulation& sim) = 0;
  // whether sample() reads the pair forces (Simulation::pair_fx): the step before keeps them
  virtual bool reads_pair_forces() const { return false; }
  virtual nlohmann::json state() const = 0;
  // onto a part made for the same run (plan and grains) as the one that saved it
  virtual void restore(const nlohmann::json& state) = 0;
  // adds its results to `record`: entries of record["observables"] and blocks of its own
  virtual void report(const SteadyWindow& window, nlohmann::json& record) const = 0;
  // the per-sample series it publishes (the record's "series" block), one value a force sample
  virtual NamedSeries series() const { return {}; }
  // A part added after a run's checkpoint was written may start at the resume instead of the
  // checkpoint being refused (LateStartingPart); it then reports nothing over a window that
  // began before its start.
  virtual bool can_start_late() const { return false; }
  virtual void start_late(std::int64_t /*steps_seen*/) {}
};

// A part that can start at a resume: it knows the step it started at (0: with the run).
class LateStartingPart : public MeasurementPart {
 public:
  bool can_start_late() const override { return true; }
  void start_late(std::int64_t steps_seen) override { started_at_step_ = steps_seen; }

 protected:
  // whether the part saw the whole window
  bool covers(const SteadyWindow& w) const { return started_at_step_ == 0 || w.first_step > started_at_step_; }
  // the observable of a window it did not see whole
  static nlohmann::json not_measured() {
    return {{"value", nullptr},
            {"stderr", nullptr},
            {"n_eff", 0},
            {"reliable", false},
            {"not_measured_because",
             "the run resumed from a checkpoint written before this measurement existed, and its steady window "
             "began before the resume"}};
  }
  std::int64_t started_at_step_ = 0;
};

}  // namespace grainflow
