#include "grainflow/core/counting_sort.hpp"

#include <omp.h>

#include <algorithm>

#include "grainflow/core/parallel.hpp"

namespace grainflow {

void CountingSort::sort(const std::uint32_t* key, std::size_t n, std::size_t key_count, int threads) {
  const int asked = std::max(1, threads);
  const std::size_t stride = key_count + 1;
  counts.assign(static_cast<std::size_t>(asked) * stride, 0);
  start.assign(key_count + 1, 0);
  order.resize(n);
#pragma omp parallel num_threads(asked)
  {
    // the team the runtime gave (it may be smaller than asked)
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    std::uint32_t* mine = counts.data() + t * stride;
    const Block range = static_block(n, t, team);
    for (std::size_t i = range.lo; i < range.hi; ++i) ++mine[key[i]];
#pragma omp barrier
#pragma omp single
    {
      // key k starts after every key before it; within it, block t after blocks < t
      std::uint32_t at = 0;
      for (std::size_t k = 0; k < key_count; ++k) {
        start[k] = at;
        for (std::size_t u = 0; u < team; ++u) {
          std::uint32_t& c = counts[u * stride + k];
          const std::uint32_t here = c;
          c = at;
          at += here;
        }
      }
      start[key_count] = at;
    }
    for (std::size_t i = range.lo; i < range.hi; ++i) order[mine[key[i]]++] = static_cast<std::uint32_t>(i);
  }
}

}  // namespace grainflow
