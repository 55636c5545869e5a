#include <gtest/gtest.h>

#include "grainflow/core/random.hpp"

using namespace grainflow;

TEST(Random, SameSeedSameStreamAndUniformMean) {
  Random a(42), b(42), c(43);
  EXPECT_EQ(a.next_u64(), b.next_u64());
  EXPECT_NE(a.next_u64(), c.next_u64());
  double s = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double u = a.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
  }
  EXPECT_NEAR(s / n, 0.5, 0.005);
}
