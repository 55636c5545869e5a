#pragma once
// The indices [0, n) ordered by a small integer key, ties in index order (a stable counting
// sort), on several threads: thread t counts the keys of its contiguous block of [0, n); the
// bucket of key k holds the blocks' indices in block order, which is the order of one pass over
// [0, n). The result does not depend on the number of threads. It serves wherever grains or pairs
// are put in bins: the list's cells, the grains' memory order, the list's transposed index and
// the springs' rows.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace grainflow {

struct CountingSort {
  std::vector<std::uint32_t> order;  // order[m]: the index at position m
  std::vector<std::uint32_t> start;  // key k's indices are order[start[k] .. start[k + 1])
  std::vector<std::uint32_t> counts;  // scratch: (key_count + 1) counts a thread
  // key[i] < key_count for i in [0, n)
  void sort(const std::uint32_t* key, std::size_t n, std::size_t key_count, int threads);
};

}  // namespace grainflow
