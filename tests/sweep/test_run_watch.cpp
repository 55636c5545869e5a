#include <gtest/gtest.h>

#include "grainflow/sweep/run_watch.hpp"
#include "grainflow/sweep/sweep_spec.hpp"

using namespace grainflow;

namespace {
ShearRunSpec spec_of(std::size_t n, int replicas = 1) {
  ShearRunSpec s;
  s.n = n;
  s.inertial_number = 0.1;
  s.strain = 2.0;
  s.replicas = replicas;
  s.preparation = PreparationMethod::Compression;  // the tests name its steps; FIRE's beside them
  return s;
}
using Clock = RunWatch::Clock;
Clock::time_point at(Clock::time_point t0, double s) {
  return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

TEST(RunWatch, PredictionSplitsTheCostModelIntoPreparationAndShear) {
  const ShearRunSpec s = spec_of(1000);
  const RunCostPrediction c = predict_run_cost(s);
  EXPECT_DOUBLE_EQ(c.n * (c.preparation_steps + c.shear_steps), predicted_particle_steps(s));
  ShearRunSpec loaded = s;
  loaded.prepared_in = "pack.json";  // a loaded packing is not compressed again
  EXPECT_EQ(predict_run_cost(loaded).preparation_steps, 0.0);
  RunCounters counters;
  const std::string line = RunWatch(s, counters).prediction();
  EXPECT_EQ(line.rfind("predicted ", 0), 0u) << line;
  EXPECT_NE(line.find("particle-steps of preparation"), std::string::npos) << line;
  EXPECT_NE(line.find(" of shear ("), std::string::npos) << line;
  EXPECT_NE(line.find(" compression steps)"), std::string::npos) << line;
  ShearRunSpec fire = s;
  fire.preparation = PreparationMethod::Fire;  // its steps are FIRE's, not a compression's
  const std::string fire_line = RunWatch(fire, counters).prediction();
  EXPECT_NE(fire_line.find(" fire steps)"), std::string::npos) << fire_line;
  EXPECT_EQ(fire_line.find("compression"), std::string::npos) << fire_line;
}

TEST(RunWatch, FirstRateIsReportedOnceAfterTheFirstStepsAndPredictsTheWholeRun) {
  const ShearRunSpec s = spec_of(1000);
  const RunCostPrediction c = predict_run_cost(s);
  RunCounters counters;
  RunWatch w(s, counters, 1.0);
  const auto t0 = Clock::now();
  EXPECT_FALSE(w.first_rate(t0));  // nothing has run
  counters.preparation_steps = 100;
  EXPECT_FALSE(w.first_rate(at(t0, 0.1)));  // steps seen: the measurement starts here
  counters.preparation_steps = 600;
  EXPECT_FALSE(w.first_rate(at(t0, 0.6)));  // less than 1 s of them
  counters.preparation_steps = 1100;        // 1000 steps of 1000 grains in 1 s: 1e6 particle-steps/s
  const auto line = w.first_rate(at(t0, 1.1));
  ASSERT_TRUE(line);
  EXPECT_NE(line->find("1e+06 particle-steps/s over the first 1.0 s"), std::string::npos) << *line;
  EXPECT_NE(line->find("predicted wall time " + human_duration(c.particle_steps() / 1e6)), std::string::npos) << *line;
  EXPECT_FALSE(w.first_rate(at(t0, 5.0)));  // once only
}

// Issue 32: the first second's rate is the loose gas's; each phase's own prediction waits for
// its settled rate: the preparation's from 5% of its predicted steps, the shear's from a second
// after its start.
TEST(RunWatch, EachPhaseIsPredictedOnceAtItsOwnSettledRate) {
  const ShearRunSpec s = spec_of(1000);
  const RunCostPrediction c = predict_run_cost(s);
  RunCounters counters;
  RunWatch w(s, counters, 1.0);
  const auto t0 = Clock::now();
  const auto settled = static_cast<std::int64_t>(RunWatch::kSettledPreparation * c.preparation_steps) + 1;
  counters.preparation_steps = settled - 2;
  EXPECT_FALSE(w.phase_rate(at(t0, 0.5)));  // still the gas: no mark yet
  counters.preparation_steps = settled;
  EXPECT_FALSE(w.phase_rate(at(t0, 1.0)));  // the mark
  counters.preparation_steps = settled + 1000;
  EXPECT_FALSE(w.phase_rate(at(t0, 2.0)));  // a second of packed steps: shorter than the window
  counters.preparation_steps = settled + 5000;  // 5000 steps of 1000 grains in 5 s: 1e6 particle-steps/s
  const auto prep = w.phase_rate(at(t0, 6.0));
  ASSERT_TRUE(prep);
  const double rest = 1000.0 * (c.preparation_steps - static_cast<double>(settled + 5000)) / 1e6;
  EXPECT_NE(prep->find("preparation: 1e+06 particle-steps/s once packed"), std::string::npos) << *prep;
  EXPECT_NE(prep->find("(" + human_duration(rest) + " for the rest)"), std::string::npos) << *prep;
  EXPECT_FALSE(w.phase_rate(at(t0, 7.0)));  // once a phase
  counters.shear_steps_max = 20000;         // shearing, resumed at step 4000
  counters.shear_steps = 4000;
  EXPECT_FALSE(w.phase_rate(at(t0, 8.0)));  // the shear's start: its first second is not its rate
  counters.shear_steps = 4500;
  EXPECT_FALSE(w.phase_rate(at(t0, 9.0)));  // the mark
  counters.shear_steps = 9500;  // 5000 steps of 1000 grains in 5 s
  const auto shear = w.phase_rate(at(t0, 14.0));
  ASSERT_TRUE(shear);
  EXPECT_NE(shear->find("shear: 1e+06 particle-steps/s over 5.0 s after its first: predicted shear time " +
                        human_duration(20.0) + " (" + human_duration(10.5) + " for the rest)"),
            std::string::npos)
      << *shear;
  EXPECT_FALSE(w.phase_rate(at(t0, 20.0)));
}

TEST(RunWatch, WorkLeftFollowsThePhaseAndTheReplicas) {
  const ShearRunSpec s = spec_of(100, 2);
  const RunCostPrediction c = predict_run_cost(s);
  RunCounters counters;
  RunWatch w(s, counters);
  EXPECT_DOUBLE_EQ(w.left_particle_steps(), c.particle_steps());
  counters.preparation_steps = 10;  // preparing the first replica
  EXPECT_DOUBLE_EQ(w.left_particle_steps(), c.particle_steps() - 100.0 * 10);
  counters.shear_steps_max = 500;  // shearing: what is left is the counted shear, not the model
  counters.shear_steps = 200;
  EXPECT_DOUBLE_EQ(w.left_particle_steps(), 100.0 * (300 + c.preparation_steps + c.shear_steps));
  counters.runs_done = 1;  // the second replica starts afresh
  counters.preparation_steps = 0;
  counters.shear_steps = 0;
  counters.shear_steps_max = 0;
  EXPECT_DOUBLE_EQ(w.left_particle_steps(), 100.0 * (c.preparation_steps + c.shear_steps));
  counters.runs_done = 2;
  EXPECT_EQ(w.left_particle_steps(), 0.0);
}

TEST(RunWatch, ProgressLineNamesThePhaseAndAnEta) {
  const ShearRunSpec s = spec_of(1000);
  RunCounters counters;
  RunWatch w(s, counters);
  const auto t0 = Clock::now();
  EXPECT_NE(w.progress_line(t0).find("ETA unknown"), std::string::npos);
  counters.preparation_steps = 50;
  w.progress_line(at(t0, 1.0));
  counters.preparation_steps = 1050;
  const std::string prep = w.progress_line(at(t0, 2.0));
  EXPECT_EQ(prep.rfind("preparing: 1050 of about ", 0), 0u) << prep;
  EXPECT_EQ(prep.find("ETA unknown"), std::string::npos) << prep;
  counters.preparation_steps = static_cast<std::int64_t>(predict_run_cost(s).preparation_steps) + 10;
  const std::string past = w.progress_line(at(t0, 2.5));
  EXPECT_NE(past.find(" compression steps, past the "), std::string::npos) << past;
  EXPECT_NE(past.find("ETA at least "), std::string::npos) << past;
  ShearRunSpec fire = s;
  fire.preparation = PreparationMethod::Fire;
  RunCounters fire_counters;
  fire_counters.preparation_steps = 10;
  const std::string fire_line = RunWatch(fire, fire_counters).progress_line(t0);
  EXPECT_EQ(fire_line.rfind("preparing: 10 of about ", 0), 0u) << fire_line;
  EXPECT_NE(fire_line.find(" fire steps"), std::string::npos) << fire_line;
  counters.shear_steps_max = 4000;
  counters.shear_steps = 1000;
  const std::string shear = w.progress_line(at(t0, 3.0));
  EXPECT_EQ(shear.rfind("shearing: 25% (1000 of 4000 steps); ", 0), 0u) << shear;
  EXPECT_NE(shear.find(", ETA "), std::string::npos) << shear;
}

TEST(RunWatch, DurationsReadAsSecondsMinutesOrHours) {
  EXPECT_EQ(human_duration(42.4), "42 s");
  EXPECT_EQ(human_duration(738), "12.3 min");
  EXPECT_EQ(human_duration(9000), "2.5 h");
  EXPECT_EQ(human_duration(-1), "unknown");
}

// A grid resumed in pieces: a job arrives at 50% from its checkpoint. The ETA must come from the
// progress of this invocation (0.1 of the job's cost in 10 s), not from the 0.6 done in all.
TEST(SweepProgress, AResumedJobsEarlierProgressIsNotCountedInTheRate) {
  SweepProgress p(2.0);          // two jobs of cost 1
  EXPECT_LT(p.eta_s(5.0), 0.0);  // nothing seen: unknown
  p.observe(0, 0.0, 1.0);        // started, its checkpoint not yet read
  p.observe(0, 0.5, 1.0);        // resumed at 50%
  EXPECT_LT(p.eta_s(5.0), 0.0);  // no progress in this invocation yet
  p.observe(0, 0.6, 1.0);
  EXPECT_DOUBLE_EQ(p.done(), 0.6);
  // 1.4 of cost left at 0.1 per 10 s (the formula before, elapsed * left / done, gave 23 s)
  EXPECT_NEAR(p.eta_s(10.0), 140.0, 1e-9);
  // it completes: 0.5 of its cost was done here, in 20 s; the second job is 1 of cost left
  p.finish(0, 1.0);
  EXPECT_DOUBLE_EQ(p.done(), 1.0);
  EXPECT_NEAR(p.eta_s(20.0), 40.0, 1e-9);
  // a fresh job counts from its first fraction seen
  p.observe(1, 0.25, 1.0);
  p.observe(1, 0.5, 1.0);
  EXPECT_NEAR(p.eta_s(30.0), 30.0 * 0.5 / 0.75, 1e-9);
}
