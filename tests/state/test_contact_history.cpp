#include <gtest/gtest.h>

#include "grainflow/state/contact_history.hpp"

using namespace grainflow;

TEST(ContactHistory, CarriesSpringsOverByPairKey) {
  // old list: 0-{1,3}, 1-{2}; new list: 0-{2,3}, 1-{2}, 2-{3}
  ContactHistory h;
  h.xi = {0.1, 0.3, 0.12};
  h.carry_over({0, 2, 3, 3, 3}, {1, 3, 2}, {0, 2, 3, 4, 4}, {2, 3, 2, 3});
  ASSERT_EQ(h.xi.size(), 4u);
  EXPECT_EQ(h.xi[0], 0.0);   // 0-2 is new
  EXPECT_EQ(h.xi[1], 0.3);   // 0-3 survives
  EXPECT_EQ(h.xi[2], 0.12);  // 1-2 survives
  EXPECT_EQ(h.xi[3], 0.0);   // 2-3 is new
}

TEST(ContactHistory, StartsEmptyWithoutAnOldList) {
  ContactHistory h;
  h.carry_over({}, {}, {0, 1, 1}, {1});
  ASSERT_EQ(h.xi.size(), 1u);
  EXPECT_EQ(h.xi[0], 0.0);
}

// The rolling variant's springs travel with the tangential ones, and stay empty without it.
TEST(ContactHistory, CarriesRollingSpringsWithTheTangentialOnes) {
  ContactHistory h;
  h.xi = {0.1, 0.3, 0.12};
  h.roll = {-0.01, 0.02, 0.0};
  h.carry_over({0, 2, 3, 3, 3}, {1, 3, 2}, {0, 2, 3, 4, 4}, {2, 3, 2, 3});
  ASSERT_EQ(h.roll.size(), 4u);
  EXPECT_EQ(h.roll[0], 0.0);
  EXPECT_EQ(h.roll[1], 0.02);  // 0-3 survives
  EXPECT_EQ(h.roll[2], 0.0);
  ContactHistory plain;
  plain.xi = {0.1, 0.3, 0.12};
  plain.carry_over({0, 2, 3, 3, 3}, {1, 3, 2}, {0, 2, 3, 4, 4}, {2, 3, 2, 3});
  EXPECT_TRUE(plain.roll.empty());
  // a pair with only a rolling spring is still held
  EXPECT_FALSE(h.holds(0));
  h.roll[0] = 1e-3;
  EXPECT_TRUE(h.holds(0));
}

TEST(ContactHistory, KeyedRollingSpringChangesSignWithThePairsOrder) {
  // R* (omega_i - omega_j) is odd in the pair: given as (2, 0), the spring of (0, 2) is its negative
  const KeyedHistory k = keyed_history(3, {2, 0}, {0, 1}, {0.5, 0.25}, {0.125, 0.0625});
  ASSERT_EQ(k.history.roll.size(), 2u);
  EXPECT_EQ(k.cols, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(k.history.xi, (std::vector<double>{0.25, 0.5}));         // the sliding spring is even
  EXPECT_EQ(k.history.roll, (std::vector<double>{0.0625, -0.125}));  // the rolling one odd
  EXPECT_TRUE(keyed_history(3, {2}, {0}, {0.5}).history.roll.empty());
}

TEST(ContactHistory, CarriesTheSameSpringsOnSeveralThreads) {
  // old: 0-{1,4}, 1-{3}, 2-{4,5}, 3-{5}; new: 0-{4}, 1-{3,5}, 2-{4}, 3-{4,5}
  const std::vector<std::uint32_t> old_rows = {0, 2, 3, 5, 6, 6, 6}, old_cols = {1, 4, 3, 4, 5, 5};
  const std::vector<std::uint32_t> new_rows = {0, 1, 3, 4, 6, 6, 6}, new_cols = {4, 3, 5, 4, 4, 5};
  ContactHistory one, two;
  one.xi = two.xi = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  one.carry_over(old_rows, old_cols, new_rows, new_cols, 1);
  two.carry_over(old_rows, old_cols, new_rows, new_cols, 2);
  EXPECT_EQ(one.xi, two.xi);
  EXPECT_EQ(one.xi, (std::vector<double>{0.2, 0.3, 0.0, 0.4, 0.0, 0.6}));
}
