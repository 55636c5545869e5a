#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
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

// The run-time width form: each chunk's sums of several quantities, added in chunk order, are
// the same bits on 1 and 3 threads and equal the sums of the chunks done one after another.
TEST(Parallel, ChunkedSumsOfAnyWidthAddFixedChunksInOrder) {
  std::vector<double> v(5000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 1.0 / static_cast<double>(i + 1);
  auto body = [&](std::size_t lo, std::size_t hi, double* out) {
    for (std::size_t i = lo; i < hi; ++i) out[i % 3] += v[i];
  };
  ChunkSums scratch;
  const std::vector<double> one = chunked_sums(v.size(), 512, 3, 1, scratch, body);
  const std::vector<double> three = chunked_sums(v.size(), 512, 3, 3, scratch, body);
  std::vector<double> expected(3, 0.0);
  for (std::size_t c = 0; c < 10; ++c) {
    std::vector<double> s(3, 0.0);
    for (std::size_t i = c * 512; i < std::min<std::size_t>(v.size(), (c + 1) * 512); ++i) s[i % 3] += v[i];
    for (std::size_t m = 0; m < 3; ++m) expected[m] += s[m];
  }
  EXPECT_EQ(one, expected);
  EXPECT_EQ(three, expected);
  EXPECT_EQ(scratch.partials.size(), 30u);  // 10 chunks x 3 sums
}

// Every chunk is run exactly once, whichever thread claims it: for teams the size of the
// split, smaller than it (a block with no owner is taken by the others), and larger.
TEST(Parallel, ChunkClaimsRunEveryChunkExactlyOnce) {
  ChunkClaims claims;
  for (int blocks : {1, 2, 3, 5}) {
    for (int team : {1, 2, 3}) {
      for (std::size_t chunks : {0u, 1u, 4u, 37u}) {
        std::vector<int> runs(chunks, 0);
        claims.reset(chunks, blocks);
#pragma omp parallel num_threads(team)
        claims.run([&](std::size_t c) {
#pragma omp atomic
          ++runs[c];
        });
        for (std::size_t c = 0; c < chunks; ++c)
          ASSERT_EQ(runs[c], 1) << "chunk " << c << " of " << chunks << ", " << blocks << " blocks, team " << team;
      }
    }
  }
}

// A thread held up on its first chunk has the rest of its block taken by the other: the first
// thread waits there (up to 10 s) until the second has run a chunk of the first's block, which
// it can only do after running the whole of its own.
TEST(Parallel, ChunkClaimsLetAnIdleThreadTakeFromASlowOne) {
  const std::size_t chunks = 37;
  const Block first = static_block(chunks, 0, 2);
  std::vector<int> by(chunks, -1);
  std::atomic<bool> stolen{false};
  ChunkClaims claims;
  claims.reset(chunks, 2);
  int team = 0;
#pragma omp parallel num_threads(2)
  {
    const int me = omp_get_thread_num();
#pragma omp single
    team = omp_get_num_threads();
    bool held = false;
    claims.run([&](std::size_t c) {
      by[c] = me;
      if (me == 1 && c < first.hi) stolen = true;
      if (me == 0 && !held && team == 2) {
        held = true;
        const double until = omp_get_wtime() + 10.0;
        while (!stolen && omp_get_wtime() < until) {
        }
      }
    });
  }
  if (team != 2) GTEST_SKIP() << "the OpenMP runtime gave one thread";
  EXPECT_TRUE(stolen) << "the idle thread took nothing from the slow thread's block";
  for (std::size_t c = first.hi; c < chunks; ++c) EXPECT_EQ(by[c], 1) << "chunk " << c;
}

// The claims start from the static split: one thread runs the chunks in order.
TEST(Parallel, ChunkClaimsOnOneThreadRunInOrder) {
  ChunkClaims claims;
  claims.reset(9, 3);
  std::vector<std::size_t> order;
#pragma omp parallel num_threads(1)
  claims.run([&](std::size_t c) { order.push_back(c); });
  std::vector<std::size_t> expected(9);
  for (std::size_t c = 0; c < 9; ++c) expected[c] = c;
  EXPECT_EQ(order, expected);
}
