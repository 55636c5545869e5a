// The finite-size verdict (issue 33, docs/model.md section 16): the long-wave share against the
// size study's thresholds, with the vortex size over the cell beside it.
#include "grainflow/run/finite_size.hpp"

#include <gtest/gtest.h>

using namespace grainflow;

namespace {
nlohmann::json readings(double share, double ell, double zero, bool bound = false) {
  nlohmann::json o = {{"long_wave_share", {{"value", share}, {"stderr", 0.01}}},
                      {"vortex_size", {{"value", ell}, {"stderr", 1.0}}},
                      {"C_yy_first_zero", {{"value", zero}, {"stderr", 0.5}}}};
  if (bound) o["vortex_size"]["bound"] = "at half the cell";
  return o;
}
}  // namespace

TEST(FiniteSize, TheShareAgainstTheThresholdsGivesTheVerdict) {
  EXPECT_EQ(finite_size_verdict(readings(0.07, 40, 26), 99.2, 99.2)["verdict"], "large_enough");
  EXPECT_EQ(finite_size_verdict(readings(kLongWaveShareLargeEnough, 40, 26), 99.2, 99.2)["verdict"], "large_enough");
  EXPECT_EQ(finite_size_verdict(readings(0.15, 40, 26), 99.2, 99.2)["verdict"], "undecided");
  EXPECT_EQ(finite_size_verdict(readings(kLongWaveShareTooSmall, 40, 26), 99.2, 99.2)["verdict"], "too_small");
  EXPECT_EQ(finite_size_verdict(readings(0.65, 49.6, 20.5, true), 99.2, 99.2)["verdict"], "too_small");
}

TEST(FiniteSize, ItCarriesTheLengthsOverTheCellAndSaysWhenTheVortexSizeIsABound) {
  const nlohmann::json v = finite_size_verdict(readings(0.29, 44.0, 17.6, true), 99.2, 49.6);
  EXPECT_DOUBLE_EQ(v["ell_over_Lx"].get<double>(), 44.0 / 99.2);
  EXPECT_DOUBLE_EQ(v["ell_over_Ly"].get<double>(), 44.0 / 49.6);
  EXPECT_DOUBLE_EQ(v["C_yy_zero_over_Lx"].get<double>(), 17.6 / 99.2);
  EXPECT_TRUE(v["ell_is_bound"].get<bool>());
  EXPECT_DOUBLE_EQ(v["long_wave_share_stderr"].get<double>(), 0.01);
}

TEST(FiniteSize, ARecordWithoutTheFieldIsNotMeasuredAndNeverTooSmall) {
  const nlohmann::json not_taken = {{"long_wave_share", {{"value", nullptr}, {"stderr", nullptr}}}};
  EXPECT_EQ(finite_size_verdict(not_taken, 99.2, 99.2)["verdict"], "not_measured");
  EXPECT_EQ(finite_size_verdict(nlohmann::json::object(), 99.2, 99.2)["verdict"], "not_measured");
  EXPECT_EQ(too_small_reason({{"observables", nlohmann::json::object()}}), "");  // written before the field part
  EXPECT_EQ(record_finite_size({{"observables", nlohmann::json::object()}})["verdict"], "not_measured");
  nlohmann::json result = {{"finite_size", finite_size_verdict(readings(0.43, 47.7, 18.6), 99.2, 99.2)}};
  EXPECT_EQ(too_small_reason(result).rfind("cell too small: the longest wavelengths hold 0.43", 0), 0u)
      << too_small_reason(result);
  result["finite_size"] = finite_size_verdict(readings(0.2, 47.7, 18.6), 99.2, 99.2);
  EXPECT_EQ(too_small_reason(result), "");
}

// records written between the field part and the verdict (results/size-study/n10000.gfdb) carry
// the share but no verdict: theirs is read from the share, by the same thresholds
TEST(FiniteSize, ARecordWithTheShareButNoVerdictGetsItsVerdictFromTheShare) {
  nlohmann::json result = {{"observables", readings(0.65, 49.6, 20.5, true)}};
  const nlohmann::json v = record_finite_size(result);
  EXPECT_EQ(v["verdict"], "too_small");
  EXPECT_TRUE(v["read_from_share"].get<bool>());
  EXPECT_TRUE(v["ell_over_Lx"].is_null());  // the cell's size is in the velocity_field part, not loaded
  EXPECT_EQ(too_small_reason(result).rfind("cell too small: the longest wavelengths hold 0.65", 0), 0u);
  EXPECT_EQ(finite_size_label(result), "too_small(share)");  // db list says where it came from
  result["velocity_field"] = {{"grid", {50, 25}}, {"cell", {2.0, 2.0}}};
  EXPECT_DOUBLE_EQ(record_finite_size(result)["ell_over_Lx"].get<double>(), 49.6 / 100.0);
  EXPECT_DOUBLE_EQ(record_finite_size(result)["ell_over_Ly"].get<double>(), 49.6 / 50.0);
  result["observables"] = readings(0.07, 40, 26);
  EXPECT_EQ(record_finite_size(result)["verdict"], "large_enough");
  EXPECT_EQ(finite_size_label(result), "large_enough(share)");
  EXPECT_EQ(too_small_reason(result), "");
  EXPECT_EQ(finite_size_label(nlohmann::json{{"observables", nlohmann::json::object()}}), "not_measured");
  // a record's own block wins over the share
  result["finite_size"] = {{"verdict", "too_small"}, {"long_wave_share", 0.3}};
  EXPECT_EQ(record_finite_size(result)["verdict"], "too_small");
  EXPECT_FALSE(record_finite_size(result).contains("read_from_share"));
  EXPECT_EQ(finite_size_label(result), "too_small");
}

// the spectrum's slope (2026-12-24): a cell whose E(k) still rises towards its size is too small
// even where its first shell holds a small share; a converged cell's flat spectrum leaves the
// share to decide; a record without the slope is judged by its share alone, as before
TEST(FiniteSize, ASpectrumStillRisingTowardsTheCellsSizeMakesItTooSmall) {
  nlohmann::json o = readings(0.07, 9.5, 26);
  o["long_wave_slope"] = {{"value", 0.24}, {"stderr", 0.1}};
  EXPECT_EQ(finite_size_verdict(o, 198.9, 198.9)["verdict"], "large_enough");
  o["long_wave_slope"]["value"] = kLongWaveSlopeTooSmall;
  const nlohmann::json v = finite_size_verdict(o, 198.9, 198.9);
  EXPECT_EQ(v["verdict"], "too_small");
  EXPECT_DOUBLE_EQ(v["long_wave_slope"].get<double>(), kLongWaveSlopeTooSmall);
  EXPECT_DOUBLE_EQ(v["thresholds"]["slope_too_small_at_most"].get<double>(), kLongWaveSlopeTooSmall);
  const nlohmann::json result = {{"finite_size", v}};
  EXPECT_EQ(too_small_reason(result).rfind("cell too small: E(k) still rises towards the cell's size, as k^-0.50", 0),
            0u)
      << too_small_reason(result);
  o["long_wave_share"]["value"] = 0.15;
  o["long_wave_slope"]["value"] = -0.2;
  EXPECT_EQ(finite_size_verdict(o, 198.9, 198.9)["verdict"], "undecided");
  o["long_wave_slope"]["value"] = -1.4;
  EXPECT_EQ(finite_size_verdict(o, 198.9, 198.9)["verdict"], "too_small");
  o.erase("long_wave_slope");
  EXPECT_EQ(finite_size_verdict(o, 198.9, 198.9)["verdict"], "undecided");
}
