// The run's preparation stage: a signal during it stops the run at once, as RunInterrupted
// that names the preparation, instead of after a large cell's minutes of preparation.
#include <gtest/gtest.h>

#include <string>

#include "grainflow/core/stop_request.hpp"
#include "grainflow/run/shear_run.hpp"

using namespace grainflow;

namespace {
// the process-wide flag raised for one scope, lowered whatever the test does
struct RaisedStop {
  RaisedStop() { stop_requested() = true; }
  ~RaisedStop() { stop_requested() = false; }
};
}  // namespace

TEST(ShearPreparation, ASignalDuringThePreparationStopsTheRunBeforeItsShear) {
  ShearRunSpec s;
  s.n = 300;
  s.strain = 1.0;
  s.threads = 1;
  RunCounters counters;
  s.counters = &counters;
  {
    RaisedStop raised;
    try {
      run_shear(s);
      FAIL() << "the run did not stop";
    } catch (const RunInterrupted& e) {
      EXPECT_NE(std::string(e.what()).find("during the preparation"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(counters.preparation_steps.load(), 64);
  EXPECT_EQ(counters.shear_steps.load(), 0);
  EXPECT_NO_THROW(run_shear(s));  // the flag lowered, the same run prepares and shears
}
