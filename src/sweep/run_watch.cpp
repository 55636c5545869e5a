#include "grainflow/sweep/run_watch.hpp"

#include <algorithm>
#include <cstdio>

#include "grainflow/sweep/sweep_spec.hpp"

namespace grainflow {

RunCostPrediction predict_run_cost(const ShearRunSpec& spec) {
  RunCostPrediction c;
  c.preparation_steps = predicted_preparation_steps(spec);
  c.preparation = to_string(spec.preparation);
  c.shear_steps = predicted_shear_steps(spec);
  c.n = static_cast<double>(spec.n);
  c.preparation_n = static_cast<double>(spec.preparation_grains());
  c.runs = std::max(1, spec.replicas);
  return c;
}

std::string human_duration(double s) {
  char buf[32];
  if (!(s >= 0.0))
    std::snprintf(buf, sizeof buf, "unknown");
  else if (s < 90.0)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400.0)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60.0);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600.0);
  return buf;
}

RunWatch::RunWatch(const ShearRunSpec& spec, const RunCounters& counters, double first_steps_s)
    : cost_(predict_run_cost(spec)), counters_(counters), first_steps_s_(first_steps_s) {}

std::string RunWatch::prediction() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "predicted %.3g particle-steps of preparation (%.0f %s steps) and %.3g of shear (%.0f steps)",
                cost_.preparation_n * cost_.preparation_steps, cost_.preparation_steps, cost_.preparation,
                cost_.n * cost_.shear_steps, cost_.shear_steps);
  std::string s = buf;
  if (cost_.runs > 1) s += ", for each of " + std::to_string(cost_.runs) + " replicas";
  return s;
}

double RunWatch::done_particle_steps() const {
  const double per_run = cost_.particle_steps_of(cost_.preparation_steps, cost_.shear_steps);
  const double now =
      cost_.particle_steps_of(static_cast<double>(counters_.preparation_steps.load(std::memory_order_relaxed)),
                              static_cast<double>(counters_.shear_steps.load(std::memory_order_relaxed)));
  return counters_.runs_done.load(std::memory_order_relaxed) * per_run + now;
}

double RunWatch::left_particle_steps() const {
  const int runs_done = counters_.runs_done.load(std::memory_order_relaxed);
  const double per_run = cost_.particle_steps_of(cost_.preparation_steps, cost_.shear_steps);
  const double later_runs = std::max(0, cost_.runs - runs_done - 1) * per_run;
  if (runs_done >= cost_.runs) return 0.0;
  const auto shear_max = counters_.shear_steps_max.load(std::memory_order_relaxed);
  double this_run;
  if (shear_max == 0)  // preparing: the rest of the predicted compression, then the shear
    this_run = cost_.particle_steps_of(
        std::max(0.0, cost_.preparation_steps -
                          static_cast<double>(counters_.preparation_steps.load(std::memory_order_relaxed))),
        cost_.shear_steps);
  else
    this_run = cost_.particle_steps_of(
        0.0, static_cast<double>(shear_max - counters_.shear_steps.load(std::memory_order_relaxed)));
  return this_run + later_runs;
}

double RunWatch::rate_now(Clock::time_point now) {
  const double done = done_particle_steps();
  if (!t_seen_) {
    if (done <= 0.0) return 0.0;
    t_seen_ = now;
    done_seen_ = done;
    return 0.0;
  }
  const double dt = std::chrono::duration<double>(now - *t_seen_).count();
  return dt > 0.0 ? (done - done_seen_) / dt : 0.0;
}

std::optional<std::string> RunWatch::first_rate(Clock::time_point now) {
  if (reported_first_) return std::nullopt;
  const double rate = rate_now(now);
  if (!t_seen_ || std::chrono::duration<double>(now - *t_seen_).count() < first_steps_s_ || rate <= 0.0)
    return std::nullopt;
  reported_first_ = true;
  const double total = cost_.particle_steps();
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "%.3g particle-steps/s over the first %.1f s: predicted wall time %s (%s for the rest)", rate,
                std::chrono::duration<double>(now - *t_seen_).count(), human_duration(total / rate).c_str(),
                human_duration(left_particle_steps() / rate).c_str());
  return std::string(buf);
}

std::optional<std::string> RunWatch::phase_rate(Clock::time_point now) {
  if (counters_.runs_done.load(std::memory_order_relaxed) > 0) return std::nullopt;  // the first run's phases
  const auto shear_max = static_cast<double>(counters_.shear_steps_max.load(std::memory_order_relaxed));
  const bool shearing = shear_max > 0.0;
  PhaseMark& mark = shearing ? shear_ : preparation_;
  const double steps = static_cast<double>(shearing ? counters_.shear_steps.load(std::memory_order_relaxed)
                                                    : counters_.preparation_steps.load(std::memory_order_relaxed));
  if (mark.reported) return std::nullopt;
  if (!mark.t) {
    if (shearing) {
      // the shear's first second holds its start (a list build, the measurement's first
      // samples): at 10^6 grains it ran at 0.70x the shear's mean rate in one run, 1.2x in another
      if (!shear_seen_) shear_seen_ = now;
      if (std::chrono::duration<double>(now - *shear_seen_).count() < first_steps_s_) return std::nullopt;
    } else if (!(cost_.preparation_steps > 0.0 && steps >= kSettledPreparation * cost_.preparation_steps)) {
      return std::nullopt;  // still the loose gas
    }
    mark.t = now;
    mark.steps = steps;
    return std::nullopt;
  }
  const double dt = std::chrono::duration<double>(now - *mark.t).count();
  if (dt < kPhaseWindow * first_steps_s_ || steps <= mark.steps) return std::nullopt;
  mark.reported = true;
  const double grains = shearing ? cost_.n : cost_.preparation_n;
  const double rate = grains * (steps - mark.steps) / dt;
  char buf[240];
  if (shearing) {
    std::snprintf(buf, sizeof buf,
                  "shear: %.3g particle-steps/s over %.1f s after its first: predicted shear time %s (%s for the rest)",
                  rate, dt, human_duration(cost_.n * shear_max / rate).c_str(),
                  human_duration(cost_.n * std::max(0.0, shear_max - steps) / rate).c_str());
  } else {
    const double rest = grains * std::max(0.0, cost_.preparation_steps - steps) / rate;
    const double so_far = std::chrono::duration<double>(now - t_start_).count();
    std::snprintf(buf, sizeof buf,
                  "preparation: %.3g particle-steps/s once packed: predicted preparation time %s (%s for the rest)",
                  rate, human_duration(so_far + rest).c_str(), human_duration(rest).c_str());
  }
  return std::string(buf);
}

std::string RunWatch::progress_line(Clock::time_point now) {
  const double rate = rate_now(now);
  const double elapsed = std::chrono::duration<double>(now - t_start_).count();
  const auto shear_max = counters_.shear_steps_max.load(std::memory_order_relaxed);
  char buf[240];
  const auto prep = counters_.preparation_steps.load(std::memory_order_relaxed);
  // a compression that runs past its prediction: the rest of it is not known, only the shear
  const bool past = shear_max == 0 && static_cast<double>(prep) > cost_.preparation_steps;
  if (past)
    std::snprintf(buf, sizeof buf, "preparing: %lld %s steps, past the %.0f predicted (not yet at rest at P)",
                  static_cast<long long>(prep), cost_.preparation, cost_.preparation_steps);
  else if (shear_max == 0)
    std::snprintf(buf, sizeof buf, "preparing: %lld of about %.0f %s steps", static_cast<long long>(prep),
                  cost_.preparation_steps, cost_.preparation);
  else
    std::snprintf(buf, sizeof buf, "shearing: %.0f%% (%lld of %lld steps)",
                  100.0 * static_cast<double>(counters_.shear_steps.load(std::memory_order_relaxed)) /
                      static_cast<double>(shear_max),
                  static_cast<long long>(counters_.shear_steps.load(std::memory_order_relaxed)),
                  static_cast<long long>(shear_max));
  std::string line = buf;
  if (cost_.runs > 1)
    line += ", run " + std::to_string(counters_.runs_done.load(std::memory_order_relaxed) + 1) + " of " +
            std::to_string(cost_.runs);
  line += "; " + human_duration(elapsed) + " so far, ETA " + (past ? "at least " : "") +
          (rate > 0.0 ? human_duration(left_particle_steps() / rate) : std::string("unknown"));
  return line;
}

void SweepProgress::observe(std::size_t j, double fraction, double cost) {
  Seen& s = running_[j];
  s.cost = cost;
  s.now = fraction;
  if (s.start < 0.0 && fraction > 0.0) s.start = fraction;
}

void SweepProgress::finish(std::size_t j, double cost) {
  const auto it = running_.find(j);
  const double start = it != running_.end() && it->second.start > 0.0 ? it->second.start : 0.0;
  if (it != running_.end()) running_.erase(it);
  finished_ += cost;
  finished_here_ += (1.0 - start) * cost;
}

double SweepProgress::done() const {
  double d = finished_;
  for (const auto& [j, s] : running_) d += s.now * s.cost;
  return d;
}

double SweepProgress::eta_s(double elapsed) const {
  double here = finished_here_;
  for (const auto& [j, s] : running_)
    if (s.start >= 0.0) here += (s.now - s.start) * s.cost;
  if (!(here > 0.0) || !(elapsed > 0.0)) return -1.0;
  return elapsed * std::max(0.0, total_ - done()) / here;
}

}  // namespace grainflow
