// Long arrays of doubles come back bit for bit (NaN, infinities, -0.0, denormals), short,
// integer and mixed arrays are left alone, nesting is followed, and the packed form is the
// smaller one in CBOR.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

#include "grainflow/core/packed_arrays.hpp"

using namespace grainflow;

namespace {
nlohmann::json awkward_doubles(std::size_t n) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  nlohmann::json a = nlohmann::json::array();
  const double specials[] = {0.0, -0.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(), 1.0};
  for (double s : specials) a.push_back(s);
  while (a.size() < n) a.push_back(g(rng));
  return a;
}

void expect_same_bits(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(b[i].is_number_float()) << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i].get<double>()), std::bit_cast<std::uint64_t>(b[i].get<double>())) << i;
  }
}
}  // namespace

TEST(PackedArrays, LongDoubleArraysRoundTripBitForBitThroughCbor) {
  nlohmann::json j = {{"v", awkward_doubles(1000)}, {"nested", {{"deep", {awkward_doubles(64), awkward_doubles(70)}}}}};
  const nlohmann::json original = j;
  pack_double_arrays(j);
  EXPECT_TRUE(j["v"].contains(kPackedDoublesKey));
  EXPECT_TRUE(j["nested"]["deep"][1].contains(kPackedDoublesKey));
  EXPECT_TRUE(j["nested"]["deep"][0].contains(kPackedDoublesKey)) << "64 values, the least that are packed";
  nlohmann::json back = nlohmann::json::from_cbor(nlohmann::json::to_cbor(j));
  unpack_double_arrays(back);
  expect_same_bits(original["v"], back["v"]);
  expect_same_bits(original["nested"]["deep"][0], back["nested"]["deep"][0]);
  expect_same_bits(original["nested"]["deep"][1], back["nested"]["deep"][1]);
  EXPECT_LT(nlohmann::json::to_cbor(j).size(), nlohmann::json::to_cbor(original).size());
}

TEST(PackedArrays, ShortIntegerAndMixedArraysStayAsTheyAre) {
  nlohmann::json ints = nlohmann::json::array(), mixed = awkward_doubles(100);
  for (int i = 0; i < 100; ++i) ints.push_back(i);
  mixed.push_back(3);  // one integer among doubles
  nlohmann::json j = {{"short", awkward_doubles(63)}, {"ints", ints}, {"mixed", mixed}, {"text", "x"}, {"n", 2.5}};
  const nlohmann::json original = j;
  pack_double_arrays(j);
  EXPECT_EQ(j.dump(), original.dump());  // dump, since NaN != NaN
  EXPECT_TRUE(j["mixed"].is_array() && j["short"].is_array());
  unpack_double_arrays(j);
  EXPECT_EQ(j.dump(), original.dump());
}

TEST(PackedArrays, AMalformedPackedArrayIsRefused) {
  nlohmann::json j = {{"v", {{kPackedDoublesKey, nlohmann::json::binary({1, 2, 3})}}}};
  EXPECT_THROW(unpack_double_arrays(j), std::runtime_error);
}
