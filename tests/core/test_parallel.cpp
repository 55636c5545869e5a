#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <vector>

#include "grainflow/core/parallel.hpp"

using namespace grainflow;

// Each thread's block of [0, n) is contiguous, and the blocks tile [0, n) in thread order
// without gaps or overlaps, for any thread count, including more threads than elements.
TEST(Parallel, ThreadBlocksTileTheRangeInOrder) {
  for (int threads : {1, 2, 3, 7}) {
    for (std::size_t n : {0u, 1u, 5u, 1001u}) {
      std::vector<Block> blocks(static_cast<std::size_t>(threads), Block{0, 0});
      int ran = 0;
#pragma omp parallel num_threads(threads) reduction(+ : ran)
      {
        blocks[static_cast<std::size_t>(omp_get_thread_num())] = this_thread_block(n);
        ran = 1;
      }
      if (ran != threads) GTEST_SKIP() << "the OpenMP runtime gave fewer threads than asked";
      std::size_t next = 0;
      for (const Block& b : blocks) {
        EXPECT_EQ(b.lo, next) << threads << " threads, n = " << n;
        EXPECT_LE(b.lo, b.hi);
        EXPECT_LE(b.hi - b.lo, n / static_cast<std::size_t>(threads) + 1);
        next = b.hi;
      }
      EXPECT_EQ(next, n) << threads << " threads";
    }
  }
}

TEST(Parallel, ChunkedSumAddsFixedChunksInOrder) {
  std::vector<double> v(5000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 1.0 / static_cast<double>(i + 1);
  std::vector<std::array<double, 1>> partials;
  auto body = [&](std::size_t lo, std::size_t hi) {
    std::array<double, 1> s{};
    for (std::size_t i = lo; i < hi; ++i) s[0] += v[i];
    return s;
  };
  const double one = chunked_sum<1>(v.size(), 512, 1, partials, body)[0];
  const double three = chunked_sum<1>(v.size(), 512, 3, partials, body)[0];
  EXPECT_EQ(partials.size(), 10u);  // ceil(5000 / 512)
  double expected = 0.0;
  for (std::size_t c = 0; c < 10; ++c) {
    double s = 0.0;
    for (std::size_t i = c * 512; i < std::min<std::size_t>(v.size(), (c + 1) * 512); ++i) s += v[i];
    expected += s;
  }
  EXPECT_EQ(one, expected);
  EXPECT_EQ(three, expected);
}
