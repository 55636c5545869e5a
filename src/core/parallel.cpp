#include "grainflow/core/parallel.hpp"

#include <omp.h>

namespace grainflow {

Block static_block(std::size_t n, std::size_t t, std::size_t threads) {
  // the first n % threads blocks take one element more, as OpenMP's schedule(static) does
  const std::size_t base = n / threads, extra = n % threads;
  const std::size_t lo = t * base + std::min(t, extra);
  return {lo, lo + base + (t < extra ? 1 : 0)};
}

Block this_thread_block(std::size_t n) {
  return static_block(n, static_cast<std::size_t>(omp_get_thread_num()),
                      static_cast<std::size_t>(omp_get_num_threads()));
}

void ChunkClaims::reset(std::size_t chunks, int threads) {
  blocks_ = static_cast<std::size_t>(std::max(threads, 1));
  if (blocks_ > capacity_) {
    cursors_ = std::make_unique<Cursor[]>(blocks_);
    capacity_ = blocks_;
  }
  for (std::size_t t = 0; t < blocks_; ++t) {
    const Block b = static_block(chunks, t, blocks_);
    cursors_[t].next.store(b.lo, std::memory_order_relaxed);
    cursors_[t].end = b.hi;
  }
}

std::size_t ChunkClaims::thread_number() { return static_cast<std::size_t>(omp_get_thread_num()); }

}  // namespace grainflow
