#pragma once
// Loop strategies kept apart from the loop bodies. Reductions are summed in fixed chunks
// whose size does not depend on the thread count, then added in chunk order: results are
// bitwise identical on 1, 2 or more threads.
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace grainflow {

inline constexpr std::size_t kReductionChunk = 2048;

// Sum over [0, n) on `threads` threads of range_body(lo, hi) -> std::array<double, M>, the
// sum over one chunk [lo, hi). The chunks are fixed (kReductionChunk elements) and added in
// order: deterministic. `partials` is caller-owned scratch so that the time-step loop does
// not allocate. The body sees a whole range so it can hoist its constants into registers.
template <std::size_t M, class RangeBody>
std::array<double, M> chunked_sum(std::size_t n, int threads, std::vector<std::array<double, M>>& partials,
                                  RangeBody&& range_body) {
  const std::size_t chunks = (n + kReductionChunk - 1) / kReductionChunk;
  partials.assign(chunks, std::array<double, M>{});
  const long long nchunks = static_cast<long long>(chunks);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long c = 0; c < nchunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kReductionChunk;
    const std::size_t hi = std::min(n, lo + kReductionChunk);
    partials[static_cast<std::size_t>(c)] = range_body(lo, hi);
  }
  std::array<double, M> total{};
  for (const auto& p : partials)
    for (std::size_t m = 0; m < M; ++m) total[m] += p[m];
  return total;
}

}  // namespace grainflow
