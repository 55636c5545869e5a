// The counting sort that bins grains and pairs (core/counting_sort.hpp) is a stable sort by key:
// against std::stable_sort on random keys, with empty keys and more threads than indices, and
// the same on every thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "grainflow/core/counting_sort.hpp"
#include "grainflow/core/random.hpp"

using namespace grainflow;

TEST(CountingSort, OrdersByKeyWithTiesInIndexOrderOnAnyNumberOfThreads) {
  Random rng(4);
  for (std::size_t n : {0u, 1u, 7u, 5000u}) {
    const std::size_t key_count = 1 + n / 3;  // many ties, and keys with no index
    std::vector<std::uint32_t> key(n);
    for (auto& k : key) k = static_cast<std::uint32_t>(rng.uniform(0.0, static_cast<double>(key_count) - 1e-9));
    std::vector<std::uint32_t> expected(n);
    std::iota(expected.begin(), expected.end(), 0u);
    std::stable_sort(expected.begin(), expected.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    for (int threads : {1, 2, 3, 16}) {
      CountingSort s;
      s.sort(key.data(), n, key_count, threads);
      EXPECT_EQ(s.order, expected) << "n = " << n << ", " << threads << " threads";
      ASSERT_EQ(s.start.size(), key_count + 1);
      EXPECT_EQ(s.start.back(), n);
      for (std::size_t k = 0; k < key_count; ++k)
        for (std::uint32_t m = s.start[k]; m < s.start[k + 1]; ++m) EXPECT_EQ(key[s.order[m]], k);
    }
  }
}
