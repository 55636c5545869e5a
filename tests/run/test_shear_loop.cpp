// The shear loop calls each observer after the steps its cadence names, in registration order;
// the first stop asked wins, the observers of that step still run, and the loop ends after it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "grainflow/run/shear_loop.hpp"
#include "grainflow/run/shear_preparation.hpp"

using namespace grainflow;

namespace {

struct Recorder : StepObserver {
  Recorder(std::int64_t every, std::string tag, std::vector<std::string>& log, std::int64_t stop_at = -1,
           LoopStop::Kind kind = LoopStop::Kind::Finished)
      : every_(every), tag_(std::move(tag)), log_(log), stop_at_(stop_at), kind_(kind) {}
  std::int64_t cadence() const override { return every_; }
  void after_step(const Simulation&, std::int64_t k, LoopStop& stop) override {
    log_.push_back(tag_ + std::to_string(k));
    if (k == stop_at_) stop.ask(kind_, tag_);
  }
  std::int64_t every_;
  std::string tag_;
  std::vector<std::string>& log_;
  std::int64_t stop_at_;
  LoopStop::Kind kind_;
};

std::unique_ptr<Simulation> small_sim() {
  ShearRunSpec s;
  s.n = 60;
  s.inertial_number = 0.3;
  nlohmann::json prep;
  return prepare_shear(s, prep);
}

// reads the pair forces after its cadence's steps, and may finish the loop after step `may`
struct ForceReader : StepObserver {
  ForceReader(std::int64_t every, std::int64_t may) : every_(every), may_(may) {}
  std::int64_t cadence() const override { return every_; }
  bool reads_pair_forces(std::int64_t) const override { return true; }
  bool may_finish(std::int64_t k) const override { return k == may_; }
  void after_step(const Simulation& sim, std::int64_t k, LoopStop&) override {
    EXPECT_NO_THROW(sim.pair_fx()) << k;
    read.push_back(k);
  }
  std::int64_t every_, may_;
  std::vector<std::int64_t> read;
};

// records after each step whether it kept the pair forces
struct KeptLog : StepObserver {
  std::int64_t cadence() const override { return 1; }
  bool may_finish(std::int64_t k) const override { return k == 13; }
  void after_step(const Simulation& sim, std::int64_t k, LoopStop&) override {
    if (sim.pair_forces_kept()) kept.push_back(k);
  }
  std::vector<std::int64_t> kept;
};

}  // namespace

TEST(ShearLoop, KeepsThePairForcesForTheirReadersAndTheStepsItMayEndOn) {
  auto sim = small_sim();
  ForceReader reader(4, -1);
  KeptLog log;
  ShearLoop loop;
  loop.add(reader);
  loop.add(log);
  loop.run(*sim, 0, 17);
  EXPECT_EQ(reader.read, (std::vector<std::int64_t>{4, 8, 12, 16}));
  // the reader's steps, the step an observer may finish after, and the last
  EXPECT_EQ(log.kept, (std::vector<std::int64_t>{4, 8, 12, 13, 16, 17}));
  EXPECT_NO_THROW(sim->pair_fx());  // the last step's, for a reader after the loop
  sim->step();                      // and the next steps keep them again
  EXPECT_TRUE(sim->pair_forces_kept());
}

TEST(ShearLoop, ObserversRunAtTheirCadencesInRegistrationOrder) {
  auto sim = small_sim();
  const std::int64_t steps0 = sim->steps();
  std::vector<std::string> log;
  Recorder every(1, "a", log), third(3, "b", log);
  ShearLoop loop;
  loop.add(third);
  loop.add(every);
  const LoopStop stop = loop.run(*sim, 10, 16);  // steps 11 .. 16 of a run resumed after 10
  EXPECT_EQ(stop.kind, LoopStop::Kind::None);
  EXPECT_EQ(sim->steps() - steps0, 6);
  EXPECT_EQ(log, (std::vector<std::string>{"a11", "b12", "a12", "a13", "a14", "b15", "a15", "a16"}));
}

TEST(ShearLoop, TheFirstStopWinsAndItsStepFinishes) {
  auto sim = small_sim();
  const std::int64_t steps0 = sim->steps();
  std::vector<std::string> log;
  Recorder done(2, "target", log, 4, LoopStop::Kind::Finished);
  Recorder signal(1, "signal", log, 4, LoopStop::Kind::Interrupted);
  Recorder after(1, "writer", log);
  ShearLoop loop;
  loop.add(done);
  loop.add(signal);
  loop.add(after);
  const LoopStop stop = loop.run(*sim, 0, 100);
  EXPECT_EQ(stop.kind, LoopStop::Kind::Finished);
  EXPECT_EQ(stop.reason, "target");
  EXPECT_EQ(sim->steps() - steps0, 4);
  EXPECT_EQ(log.back(), "writer4");  // the step's last observer ran
}
