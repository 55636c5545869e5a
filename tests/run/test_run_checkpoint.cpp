// A run stopped at arbitrary moments and resumed from its checkpoints gives bitwise the same
// result as the uninterrupted run; a checkpoint is gzipped, its columns packed, and a plain CBOR
// one (as written before) still resumes bitwise; a truncated one or one of another run is refused; a checkpoint of the
// format-1 code (one measurement object, before the run's parts) resumes, translated; one that
// lacks a part's state is refused by the part's name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <string>

#include "grainflow/core/gzip.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/core/packed_arrays.hpp"
#include "grainflow/run/run_checkpoint.hpp"
#include "grainflow/run/shear_run.hpp"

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
  for (const char* part : {"observables", "series", "psi", "pdfs", "velocity_profile", "steady_state", "velocity_field",
                           "transverse_diffusion"})
    EXPECT_EQ(resumed[part], whole[part]) << part;
  EXPECT_EQ(resumed["steps"], whole["steps"]);
}

namespace {
// a run of small_run() stopped by its wall limit, `sittings` times: its checkpoint's path (a
// wall limit of 1e-9 s stops at the first check on any machine; 0.01 s part way, as above)
std::string interrupted(const std::string& name, int sittings, double wall_limit_s) {
  ShearRunSpec s = small_run();
  s.checkpoint = testing::TempDir() + "/" + name;
  std::filesystem::remove(s.checkpoint);
  s.wall_limit_s = wall_limit_s;
  for (int i = 0; i < sittings; ++i) EXPECT_THROW(run_shear(s), RunInterrupted) << "sitting " << i;
  return s.checkpoint;
}

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void overwrite(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}
}  // namespace

TEST(Checkpoint, IsWrittenGzippedWithPackedColumnsAndOneCopyOfTheGrains) {
  const std::string path = interrupted("compact.cbor", 3, 0.01);
  const std::vector<std::uint8_t> bytes = bytes_of(path);
  ASSERT_TRUE(is_gzip(bytes));
  const nlohmann::json stored = nlohmann::json::from_cbor(gzip_decompress(bytes));
  EXPECT_TRUE(stored["simulation"]["particles"]["x"].contains(kPackedDoublesKey));
  EXPECT_FALSE(stored.contains("grains")) << "the grains are in simulation.particles";
  const nlohmann::json cp = read_checkpoint_file(path);
  EXPECT_TRUE(cp["simulation"]["particles"]["x"].is_array());
  // what the plain CBOR of before would take, against the file
  const std::size_t plain = nlohmann::json::to_cbor(cp).size();
  std::cout << "[   INFO   ] checkpoint of " << small_run().n << " grains: " << bytes.size() << " bytes against "
            << plain << " as plain CBOR\n";
  EXPECT_LT(10 * bytes.size(), 9 * plain);
  // written and read again, the whole checkpoint is the same (dumped: NaN != NaN)
  const std::string again = testing::TempDir() + "/compact-again.cbor";
  write_checkpoint(again, cp);
  EXPECT_EQ(read_checkpoint_file(again).dump(), cp.dump());
  std::filesystem::remove(path);
  std::filesystem::remove(again);
}

TEST(Checkpoint, APlainCborCheckpointAsWrittenBeforeResumesBitwise) {
  const nlohmann::json whole = run_shear(small_run());
  const std::string path = interrupted("plain.cbor", 3, 0.01);
  const std::vector<std::uint8_t> plain = nlohmann::json::to_cbor(read_checkpoint_file(path));
  overwrite(path, plain);
  ASSERT_FALSE(is_gzip(bytes_of(path)));
  ShearRunSpec s = small_run();
  s.checkpoint = path;
  std::string said;
  const nlohmann::json resumed = run_shear(s, [&](const std::string& m) { said += m + "\n"; });
  EXPECT_NE(said.find("resumed from " + path), std::string::npos) << said;
  for (const char* part : {"observables", "series", "psi", "pdfs", "transverse_diffusion"})
    EXPECT_EQ(resumed[part], whole[part]) << part;
}

TEST(Checkpoint, ACorruptCheckpointIsRefusedByName) {
  const std::string path = interrupted("corrupt.cbor", 1, 1e-9);
  std::vector<std::uint8_t> bytes = bytes_of(path);
  bytes.resize(bytes.size() / 2);
  overwrite(path, bytes);
  ShearRunSpec s = small_run();
  s.checkpoint = path;
  try {
    run_shear(s);
    FAIL() << "resumed a truncated checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable checkpoint"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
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

namespace {

// written by grainflow 7cefeb5 (format 1): `run --I 0.3 --K 1e-3 --N 300 --strain 3 --seed 6
// --threads 1 --checkpoint ...`, stopped by SIGINT at shear step 5824 of 10 000
const std::string kV1Fixture =
    std::string(GRAINFLOW_SOURCE_DIR) + "/tests/data/checkpoint-v1/I0.3_N300_seed6_step5824.cbor";

// the observables of the parts that came after format 1 (issue 33)
const std::set<std::string> kLateParts = {"vortex_size", "C_yy_first_zero", "long_wave_share", "D_over_d2gd",
                                          "D_over_ell_d_gd"};

ShearRunSpec fixture_run() {
  ShearRunSpec s = small_run();  // the fixture's parameters
  s.threads = 1;
  s.preparation = PreparationMethod::Compression;  // written before FIRE was the default
  return s;
}

nlohmann::json read_cbor(const std::string& path) { return nlohmann::json::from_cbor(bytes_of(path)); }

std::string copy_of(const nlohmann::json& cp, const std::string& name) {
  const std::string path = testing::TempDir() + "/" + name;
  write_checkpoint(path, cp);
  return path;
}

// Whether this build repeats the arithmetic of the build that wrote the fixture (7cefeb5's
// Release build with -march=native on this kind of machine): then its uninterrupted run passes
// through the fixture's state and the resumed record must equal it bitwise. A build that rounds
// otherwise (the sanitizers' -O1 without -march=native, another CPU, or a measurement that sums
// in another order, as the chunked sums of issue 32 do) differs in the last bits of some series
// already before the stop: its records then agree with the fixture's run only within their
// errors. `resumed`'s samples before the stop are the fixture's; every series is compared there.
bool repeats_the_writer(const nlohmann::json& whole, const nlohmann::json& resumed) {
  const std::size_t before = read_cbor(kV1Fixture)["measurement"]["series"]["F"].size();
  for (const auto& [name, series] : whole["series"].items()) {
    if (!resumed["series"].contains(name)) continue;
    const nlohmann::json& r = resumed["series"][name];
    for (std::size_t i = 0; i < before && i < series.size() && i < r.size(); ++i)
      if (!(series[i] == r[i])) return false;
  }
  return true;
}

// a resumed observable against the uninterrupted run's: bitwise where this build repeats the
// writer's arithmetic, else within 5 combined standard errors
void expect_same_run(const nlohmann::json& a, const nlohmann::json& b, bool bitwise, const std::string& what) {
  if (bitwise) {
    EXPECT_EQ(a, b) << what;
    return;
  }
  if (b["value"].is_null() || a["value"].is_null() || !b["stderr"].is_number() || !a["stderr"].is_number()) return;
  const double x = a["value"].get<double>(), y = b["value"].get<double>();
  const double se = std::hypot(a["stderr"].get<double>(), b["stderr"].get<double>());
  EXPECT_LE(std::abs(x - y), 5.0 * se) << what << ": " << x << " vs " << y;
}

}  // namespace

TEST(Checkpoint, AFormatOneCheckpointIsTranslatedPartByPart) {
  const nlohmann::json old = read_cbor(kV1Fixture);
  ASSERT_EQ(old["key"]["format"], kCheckpointFormatV1);
  const nlohmann::json m = measurement_state_from_v1(old["measurement"]);
  const nlohmann::json& om = old["measurement"];
  const nlohmann::json& p = m["parts"];
  EXPECT_EQ(m["steps_seen"], om["steps_seen"]);
  EXPECT_EQ(m["sample_step"], om["sample_step"]);
  EXPECT_EQ(p["stress_structure"]["series"]["syy"], om["series"]["syy"]);
  EXPECT_EQ(p["stress_structure"]["series"]["w_excess"], om["series"]["w_excess"]);
  EXPECT_EQ(p["stress_structure"]["acc"], om["acc"]);
  EXPECT_EQ(p["contact_forces"]["series"]["F"], om["series"]["F"]);
  EXPECT_EQ(p["velocities_accelerations"]["series"]["dv"], om["series"]["dv"]);
  EXPECT_EQ(p["definition_readings"]["series"]["F_normal"], om["series"]["F_normal"]);
  EXPECT_EQ(p["persistence"]["psi"], om["psi"]);
  EXPECT_EQ(p["profile_layers"]["layer_sxy"], om["layer_sxy"]);
  ASSERT_EQ(p["contact_forces"]["chunks"].size(), om["chunks"].size());
  for (std::size_t c = 0; c < om["chunks"].size(); ++c) {
    EXPECT_EQ(p["contact_forces"]["chunks"][c]["abs_fy"], om["chunks"][c]["abs_fy"]);
    EXPECT_EQ(p["velocities_accelerations"]["chunks"][c]["ay"], om["chunks"][c]["ay"]);
    EXPECT_EQ(p["profile_layers"]["chunks"][c]["profile"], om["chunks"][c]["profile"]);
  }
}

TEST(Checkpoint, AFormatOneCheckpointResumesToTheUninterruptedRecord) {
  const nlohmann::json whole = run_shear(fixture_run());
  ShearRunSpec s = fixture_run();
  // the fixture's own bytes: a plain CBOR file as the format-1 code wrote it
  s.checkpoint = testing::TempDir() + "/v1.cbor";
  std::filesystem::copy_file(kV1Fixture, s.checkpoint, std::filesystem::copy_options::overwrite_existing);
  const nlohmann::json resumed = run_shear(s);
  const bool bitwise = repeats_the_writer(whole, resumed);
  if (!bitwise)
    std::cout << "[   NOTE   ] this build does not repeat the fixture writer's arithmetic: compared within errors\n";
  EXPECT_EQ(resumed["steps"], whole["steps"]);
  if (bitwise) {
    EXPECT_EQ(resumed["steady_state"]["start_sample"], whole["steady_state"]["start_sample"]);
  }
  // the samples before the stop are the fixture's, whatever the build
  const nlohmann::json before = read_cbor(kV1Fixture)["measurement"]["series"]["F"];
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(resumed["series"]["F"][i], before[i]) << i;
  for (const auto& [k, o] : whole["observables"].items())
    if (!kLateParts.contains(k)) expect_same_run(resumed["observables"][k], o, bitwise, k);
  EXPECT_EQ(resumed["series"]["strain"].size(), whole["series"]["strain"].size());
  // the measurements that came after format 1 start at the resume: not over a window begun before it
  for (const std::string& k : kLateParts) {
    EXPECT_TRUE(resumed["observables"][k]["value"].is_null()) << k;
    EXPECT_TRUE(resumed["observables"][k].contains("not_measured_because")) << k;
  }
}

TEST(Checkpoint, AnOlderStateWithoutTheLaterSeriesReportsThemNotMeasured) {
  nlohmann::json old = read_cbor(kV1Fixture);
  // the format-1 code itself read checkpoints from before the readings the paper leaves open
  // and the height control's weights: their samples are not taken, so no value from part of the run
  for (const char* k : {"F_once", "F_magnitude", "F_normal", "dv_local", "w", "w_excess"})
    old["measurement"]["series"].erase(k);
  old["measurement"].erase("acc_w");
  ShearRunSpec s = fixture_run();
  s.checkpoint = copy_of(old, "v1-older.cbor");
  const nlohmann::json resumed = run_shear(s), whole = run_shear(fixture_run());
  const nlohmann::json &o = resumed["observables"], &w = whole["observables"];
  for (const char* k : {"F_once", "F_magnitude", "F_normal", "dv_local_over_gd"}) {
    EXPECT_TRUE(w[k]["value"].is_number()) << k;
    EXPECT_TRUE(o[k]["value"].is_null()) << k;
  }
  const bool bitwise = repeats_the_writer(whole, resumed);
  expect_same_run(o["F"], w["F"], bitwise, "F");
  // sigma_yy keeps its value and falls back to the error without the weighting
  if (bitwise) {
    EXPECT_EQ(o["sigma_yy_over_P"]["value"], w["sigma_yy_over_P"]["value"]);
  }
  EXPECT_EQ(o["sigma_yy_over_P"]["method"], "height-control identity");
  EXPECT_EQ(w["sigma_yy_over_P"]["method"], "height-control identity with the S-weighting");
}

TEST(Checkpoint, ACheckpointLackingAPartsStateIsRefusedByItsName) {
  nlohmann::json cp = read_cbor(kV1Fixture);
  cp["measurement"] = measurement_state_from_v1(cp["measurement"]);
  cp["measurement"]["parts"].erase("persistence");
  cp["key"] = checkpoint_key(fixture_run());
  ShearRunSpec s = fixture_run();
  s.checkpoint = copy_of(cp, "no-part.cbor");
  try {
    run_shear(s);
    FAIL() << "resumed a checkpoint without the persistence part";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"persistence\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot be resumed"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, APartThatCameLaterStartsAtTheResumeAndSaysWhatItMissed) {
  // a format-2 checkpoint written before the velocity field part existed
  nlohmann::json cp = read_cbor(kV1Fixture);
  cp["measurement"] = measurement_state_from_v1(cp["measurement"]);
  cp["key"] = checkpoint_key(fixture_run());
  ASSERT_FALSE(cp["measurement"]["parts"].contains("velocity_field"));
  ShearRunSpec s = fixture_run();
  s.checkpoint = copy_of(cp, "late-part.cbor");
  const nlohmann::json r = run_shear(s);  // not refused
  EXPECT_TRUE(r["observables"]["vortex_size"]["value"].is_null());
  EXPECT_NE(r["observables"]["vortex_size"]["not_measured_because"].get<std::string>().find("resumed"),
            std::string::npos);
  EXPECT_TRUE(r["observables"]["F"]["value"].is_number());
}
