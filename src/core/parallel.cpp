#include "grainflow/core/parallel.hpp"

#include <omp.h>

namespace grainflow {

Block this_thread_block(std::size_t n) {
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const auto nt = static_cast<std::size_t>(omp_get_num_threads());
  // the first n % nt threads take one element more, as OpenMP's schedule(static) does
  const std::size_t base = n / nt, extra = n % nt;
  const std::size_t lo = t * base + std::min(t, extra);
  return {lo, lo + base + (t < extra ? 1 : 0)};
}

}  // namespace grainflow
