#pragma once
// Loop strategies kept apart from the loop bodies. Reductions are summed in fixed chunks
// whose size does not depend on the thread count, then added in chunk order: results are
// bitwise identical on 1, 2 or more threads.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

namespace grainflow {

// Pair loops run in chunks of this many listed pairs (it also sizes the pair loop's
// compaction buffers on the stack).
inline constexpr std::size_t kPairChunk = 2048;
// The pair loop's force pass works on blocks of this many touching pairs: its contiguous
// buffers (14 arrays of doubles) stay in the L1 cache.
inline constexpr std::size_t kForceBlock = 256;
// Grain loops run in chunks of this many grains: small enough that two threads share 10^4
// grains evenly (chunks of 2048 split them 3:2, and the faster thread waited at the barrier:
// docs/performance.md).
inline constexpr std::size_t kGrainChunk = 512;

// [lo, hi) of chunk c of [0, n)
struct Block {
  std::size_t lo, hi;
};
inline std::size_t chunk_count(std::size_t n, std::size_t chunk) { return (n + chunk - 1) / chunk; }
inline Block chunk_block(std::size_t c, std::size_t n, std::size_t chunk) {
  return {c * chunk, std::min(n, (c + 1) * chunk)};
}

// The chunk sums added in chunk order (the one order every caller uses: same bits everywhere).
template <std::size_t M>
std::array<double, M> sum_in_order(const std::vector<std::array<double, M>>& partials) {
  std::array<double, M> total{};
  for (const auto& p : partials)
    for (std::size_t m = 0; m < M; ++m) total[m] += p[m];
  return total;
}

// Block t of [0, n) split into `threads` contiguous blocks as schedule(static) splits it.
Block static_block(std::size_t n, std::size_t t, std::size_t threads);

// Inside a parallel region: the calling thread's contiguous block of [0, n) (a static
// schedule). Loops that split [0, n) this way give each thread the same elements, so one may
// follow another without a barrier when element i depends only on element i.
Block this_thread_block(std::size_t n);

// Chunks [0, chunks) shared out inside a parallel region, each run exactly once: every thread
// starts on its own contiguous block, in order (the grains it just moved are in its cache), and
// a thread that runs out takes the next chunks of the other blocks. On this VM two threads'
// halves of the pair loop differ by 10-15% a step, at random (one vCPU is briefly slower), and
// a static schedule made the other wait at the barrier that long. Results must be kept per
// chunk, not per thread, so that they do not depend on which thread ran a chunk.
class ChunkClaims {
 public:
  ChunkClaims() = default;
  // the cursors are scratch for one loop: a copy starts empty
  ChunkClaims(const ChunkClaims&) {}
  ChunkClaims& operator=(const ChunkClaims&) { return *this; }
  // before the parallel region: `chunks` chunks in `threads` blocks (the static split)
  void reset(std::size_t chunks, int threads);
  // inside the region, on every thread of the team: body(c) for the chunks this thread claims;
  // no barrier at the end
  template <class Body>
  void run(Body&& body);

 private:
  struct alignas(64) Cursor {  // one cache line each: the owner's claims do not bounce
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  std::unique_ptr<Cursor[]> cursors_;
  std::size_t blocks_ = 0, capacity_ = 0;
  static std::size_t thread_number();
};

template <class Body>
void ChunkClaims::run(Body&& body) {
  const std::size_t first = thread_number();
  for (std::size_t s = 0; s < blocks_; ++s) {
    Cursor& cur = cursors_[(first + s) % blocks_];
    // relaxed: a claim orders nothing; the chunks' results are published by the barrier after
    for (std::size_t c = cur.next.fetch_add(1, std::memory_order_relaxed); c < cur.end;
         c = cur.next.fetch_add(1, std::memory_order_relaxed))
      body(c);
  }
}

// Sum over [0, n) on `threads` threads of range_body(lo, hi) -> std::array<double, M>, the
// sum over one chunk [lo, hi) of `chunk` elements, the chunks added in order: deterministic.
// `partials` is caller-owned scratch so that the time-step loop does not allocate. The body
// sees a whole range so it can hoist its constants into registers.
template <std::size_t M, class RangeBody>
std::array<double, M> chunked_sum(std::size_t n, std::size_t chunk, int threads,
                                  std::vector<std::array<double, M>>& partials, RangeBody&& range_body) {
  const std::size_t chunks = chunk_count(n, chunk);
  partials.assign(chunks, std::array<double, M>{});
  const long long nchunks = static_cast<long long>(chunks);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long c = 0; c < nchunks; ++c) {
    const Block b = chunk_block(static_cast<std::size_t>(c), n, chunk);
    partials[static_cast<std::size_t>(c)] = range_body(b.lo, b.hi);
  }
  return sum_in_order(partials);
}

// The same for `width` sums known only at run time (a histogram's bins, one dot product per
// open origin): range_body(lo, hi, out) adds the chunk's sums into out[0, width), which starts
// at zero. Returns the chunk sums added in chunk order, in `scratch` (caller-owned: the
// measurement samples often, and would otherwise allocate at every sample).
struct ChunkSums {
  std::vector<double> partials, total;
};
template <class RangeBody>
const std::vector<double>& chunked_sums(std::size_t n, std::size_t chunk, std::size_t width, int threads,
                                        ChunkSums& scratch, RangeBody&& range_body) {
  const std::size_t chunks = chunk_count(n, chunk);
  scratch.partials.assign(chunks * width, 0.0);
  const long long nchunks = static_cast<long long>(chunks);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long c = 0; c < nchunks; ++c) {
    const Block b = chunk_block(static_cast<std::size_t>(c), n, chunk);
    range_body(b.lo, b.hi, scratch.partials.data() + static_cast<std::size_t>(c) * width);
  }
  scratch.total.assign(width, 0.0);
  for (std::size_t c = 0; c < chunks; ++c)
    for (std::size_t m = 0; m < width; ++m) scratch.total[m] += scratch.partials[c * width + m];
  return scratch.total;
}

}  // namespace grainflow
