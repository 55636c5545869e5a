// A run stopped at arbitrary moments and resumed from its checkpoints gives bitwise the same
// result as the uninterrupted run; a checkpoint of another run is refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "grainflow/core/input_error.hpp"
#include "grainflow/sim/shear_run.hpp"

using namespace grainflow;

namespace {
ShearRunSpec small_run() {
  ShearRunSpec s;
  s.inertial_number = 0.3;
  s.n = 300;
  s.strain = 3.0;
  s.seed = 6;
  return s;
}
}  // namespace

TEST(Checkpoint, ResumedRunEqualsTheUninterruptedOneBitwise) {
  const nlohmann::json whole = run_shear(small_run());

  ShearRunSpec s = small_run();
  s.checkpoint = testing::TempDir() + "/resume.cbor";
  std::filesystem::remove(s.checkpoint);
  s.checkpoint_interval_s = 1e6;  // only at the wall limit
  s.wall_limit_s = 0.01;  // several stops even on a fast machine (0.05 s gave only 2 here once the kernel sped up)
  int interruptions = 0;
  nlohmann::json resumed;
  for (;;) {
    try {
      resumed = run_shear(s);
      break;
    } catch (const RunInterrupted&) {
      ++interruptions;
      ASSERT_TRUE(std::filesystem::exists(s.checkpoint));
      ASSERT_LT(interruptions, 10000);
    }
  }
  EXPECT_GE(interruptions, 3);
  EXPECT_FALSE(std::filesystem::exists(s.checkpoint)) << "a finished run removes its checkpoint";
  for (const char* part : {"observables", "series", "psi", "pdfs", "velocity_profile", "steady_state"})
    EXPECT_EQ(resumed[part], whole[part]) << part;
  EXPECT_EQ(resumed["steps"], whole["steps"]);
}

TEST(Checkpoint, ACheckpointOfAnotherRunIsRefused) {
  ShearRunSpec s = small_run();
  s.checkpoint = testing::TempDir() + "/other.cbor";
  std::filesystem::remove(s.checkpoint);
  s.wall_limit_s = 0.02;
  EXPECT_THROW(run_shear(s), RunInterrupted);
  ASSERT_TRUE(std::filesystem::exists(s.checkpoint));
  ShearRunSpec other = s;
  other.seed = 7;  // different parameters, same file
  try {
    run_shear(other);
    FAIL() << "resumed a checkpoint of another run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other parameters"), std::string::npos) << e.what();
  }
  std::filesystem::remove(s.checkpoint);
}
