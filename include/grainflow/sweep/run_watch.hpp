#pragma once
// What a run will cost and how far it has got, in words for the user. Before it starts: the
// predicted particle-steps of its preparation and of its shear (the cost model of
// sweep_spec.hpp). Once its first steps have run: the wall time predicted at their rate. Then,
// when asked: a progress line with an ETA. It only reads the run's RunCounters (shear_run.hpp),
// from another thread; no physics here.
#include <chrono>
#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include "grainflow/run/shear_run.hpp"

namespace grainflow {

struct RunCostPrediction {
  double preparation_steps = 0.0;  // preparation steps of one run, by `preparation`
  const char* preparation = "";    // the preparation's method, to name its steps (set with them)
  double shear_steps = 0.0;        // shear steps of one run (at most, for a target-error run)
  double n = 0.0;                  // grains
  double preparation_n = 0.0;      // grains the preparation moves (a tiled packing's tile)
  int runs = 1;                    // replicas
  // particle-steps of `prep` preparation steps and `shear` shear steps
  double particle_steps_of(double prep, double shear) const {
    return grainflow::particle_steps(n, preparation_n, prep, shear);
  }
  double particle_steps() const { return particle_steps_of(preparation_steps, shear_steps) * runs; }
};
RunCostPrediction predict_run_cost(const ShearRunSpec& spec);

// "42 s", "12.3 min", "2.5 h"
std::string human_duration(double seconds);

class RunWatch {
 public:
  using Clock = std::chrono::steady_clock;
  // `first_steps_s`: the wall time over which the rate of the first steps is measured
  RunWatch(const ShearRunSpec& spec, const RunCounters& counters, double first_steps_s = 1.0);

  // before the run: "predicted 2.4e+07 particle-steps of preparation (24000 compression steps) and 1.4e+10 of shear
  // (15 strain units, 1.4e+07 steps)"
  std::string prediction() const;
  // once, when the first steps have run for first_steps_s: "... particle-steps/s over the first 1.0 s: predicted wall
  // time 12.3 min"; otherwise nothing
  std::optional<std::string> first_rate(Clock::time_point now);
  // once in each phase of the first run, when its rate has settled, the time that phase takes
  // at it. The first second's rate is a loose gas's, which at 10^6 grains ran 2x as fast as the
  // packed grains: from it a preparation of 6.4 minutes was predicted to take 3.2. The rate is
  // measured over kPhaseWindow x first_steps_s: one second at 10^6 grains is 40 steps, and held a
  // sample of the velocity field or not (3.2e7 against a mean of 4.0e7 particle-steps/s).
  // Preparing, from kSettledPreparation of the predicted steps: "preparation: 3.5e+07
  // particle-steps/s once packed: predicted preparation time 6.1 min (5.7 min for the rest)".
  // Shearing, from first_steps_s after its start (a list build, the measurement's first
  // samples): "shear: 4.0e+07 particle-steps/s over 5.0 s after its first: predicted shear time
  // 35 s (29 s for the rest)".
  std::optional<std::string> phase_rate(Clock::time_point now);
  static constexpr double kSettledPreparation = 0.05;
  static constexpr double kPhaseWindow = 5.0;
  // "preparing: 12000 of about 24000 compression steps; 40 s so far, ETA 2.1 min" or "shearing: 35% (...)"
  std::string progress_line(Clock::time_point now);

  // particle-steps done since the run started, and still to do (predicted), as the counters say now
  double done_particle_steps() const;
  double left_particle_steps() const;

 private:
  double rate_now(Clock::time_point now);

  RunCostPrediction cost_;
  const RunCounters& counters_;
  double first_steps_s_;
  bool reported_first_ = false;
  // where a phase's settled rate is measured from: the moment and that phase's step counter
  struct PhaseMark {
    std::optional<Clock::time_point> t;
    double steps = 0.0;
    bool reported = false;
  };
  PhaseMark preparation_, shear_;
  std::optional<Clock::time_point> shear_seen_;  // the first moment the shear was seen
  // the first moment steps were seen, and what was done then (a resumed run starts above 0)
  std::optional<Clock::time_point> t_seen_;
  double done_seen_ = 0.0;
  Clock::time_point t_start_ = Clock::now();
};

// The whole sweep's progress and ETA, in units of predicted cost. The rate is that of this
// invocation alone: a job resumed from its checkpoint arrives with part of its cost done
// before, and counting that part as done in the present elapsed time made the ETA of a
// resumed multi-hour grid read a minute, growing by the minute.
class SweepProgress {
 public:
  explicit SweepProgress(double total_cost) : total_(total_cost) {}
  // job `j` of predicted cost `cost` is `fraction` done; the first fraction above 0 seen for a
  // job is where it started in this invocation
  void observe(std::size_t j, double fraction, double cost);
  // job `j` has ended (completed, failed or stopped)
  void finish(std::size_t j, double cost);
  // predicted cost done, counting what earlier invocations did
  double done() const;
  // seconds left at this invocation's rate after `elapsed` seconds of it; < 0 while unknown
  double eta_s(double elapsed) const;

 private:
  struct Seen {
    double start = -1.0, now = 0.0, cost = 0.0;  // start < 0: nothing seen yet
  };
  double total_;
  double finished_ = 0.0, finished_here_ = 0.0;  // cost of ended jobs; of that, done in this invocation
  std::map<std::size_t, Seen> running_;
};

}  // namespace grainflow
