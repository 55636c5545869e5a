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
