// Micro-benchmarks of the engine's kernels on a sheared packing (Google Benchmark), and the
// machine's own limits for the roofline of docs/performance.md: peak double-precision FMA
// throughput of one core and the triad bandwidth from L2 and from memory. The whole time step,
// against LAMMPS, is `grainflow bench`, tools/bench_matrix.sh and tools/bench_vs_lammps.sh.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

#include "grainflow/measure/autocorrelation.hpp"
#include "grainflow/measure/velocity_field.hpp"
#include "grainflow/run/shear_run.hpp"

namespace {

std::unique_ptr<grainflow::Simulation> sheared(std::size_t n, int threads) {
  grainflow::ShearRunSpec s;
  s.n = n;
  s.inertial_number = 0.1;
  s.softness = 1e-3;
  s.threads = threads;
  nlohmann::json prep;
  auto sim = grainflow::prepare_shear(s, prep);
  sim->run_steps(2000);
  return sim;
}

void BM_TimeStep(benchmark::State& state) {
  auto sim = sheared(static_cast<std::size_t>(state.range(0)), static_cast<int>(state.range(1)));
  sim->keep_pair_forces(false);  // as a run's steps between samples (Simulation::keep_pair_forces)
  for (auto _ : state) sim->step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(state.range(0)), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TimeStep)->Args({2000, 1})->Args({10000, 1})->Args({10000, 2})->Unit(benchmark::kMicrosecond);

void BM_VerletBuild(benchmark::State& state) {
  auto sim = sheared(static_cast<std::size_t>(state.range(0)), 1);
  grainflow::VerletList list;
  for (auto _ : state) {
    list.build(sim->particles(), sim->box(), sim->params().skin, 1);
    benchmark::DoNotOptimize(list.partner.data());
  }
  state.counters["pairs"] = static_cast<double>(list.pair_count());
}
BENCHMARK(BM_VerletBuild)->Arg(10000)->Unit(benchmark::kMicrosecond);

// One psi sample (issue 32's bar at (0.9, 1e-3)): the new sample's dot products with every open
// origin, at the measurement plan's sizes (800 lags, an origin every 16 samples: 50 open), after
// the origins have filled. Arguments: grains, threads.
void BM_PsiSample(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  grainflow::Autocorrelation psi(n, 800, 16, 16);
  std::vector<double> v(n);
  std::size_t s = 0;
  auto next = [&] {
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<double>((i * 7919 + s * 104729) % 1000) * 1e-3 - 0.5;
    ++s;
  };
  for (int k = 0; k < 800; ++k) next(), psi.add(v, threads);
  next();
  for (auto _ : state) psi.add(v, threads);
  state.counters["origin_grain_products_per_s"] = benchmark::Counter(
      50.0 * static_cast<double>(n) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PsiSample)->Args({10000, 1})->Args({100000, 1})->Args({100000, 2})->Unit(benchmark::kMicrosecond);

// One velocity-field sample (issue 33's measurement, at every force sample), in its two parts:
// the correlations C_yy(x), C_xx(y) on the extended grid, and the energy shells of the
// sheared-frame grid, on grains spread over a Lees-Edwards cell of solid fraction 0.8 with
// cells of about 2 d (field_cells), as the run's part sizes them. Arguments: grains, threads.
struct FieldBench {
  std::vector<double> x, y, ux, uy;
  grainflow::FieldSample f{};
  std::size_t cells = 0;
  explicit FieldBench(std::size_t n) : x(n), y(n), ux(n), uy(n) {
    const double l = std::sqrt(static_cast<double>(n) * 0.785 / 0.8);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = l * static_cast<double>((i * 7919) % 100003) / 100003.0;
      y[i] = l * static_cast<double>((i * 104729) % 99991) / 99991.0;
      ux[i] = static_cast<double>((i * 31) % 1000) * 1e-3 - 0.5;
      uy[i] = static_cast<double>((i * 37) % 1000) * 1e-3 - 0.5;
    }
    f = {x.data(), y.data(), ux.data(), uy.data(), n, l, l, 0.3 * l};
    cells = grainflow::field_cells(l);
  }
};

void BM_FieldCorrelations(benchmark::State& state) {
  const FieldBench b(static_cast<std::size_t>(state.range(0)));
  grainflow::FieldScratch scratch;  // as the run's part keeps it
  for (auto _ : state) {
    auto c = grainflow::field_correlations(b.f, b.cells, b.cells, static_cast<int>(state.range(1)), scratch);
    benchmark::DoNotOptimize(c.cyy_x.data());
  }
  state.counters["cells"] = static_cast<double>(b.cells * b.cells);
}
BENCHMARK(BM_FieldCorrelations)
    ->Args({10000, 1})
    ->Args({100000, 1})
    ->Args({1000000, 1})
    ->Args({1000000, 2})
    ->Unit(benchmark::kMicrosecond);

void BM_FieldSpectrum(benchmark::State& state) {
  const FieldBench b(static_cast<std::size_t>(state.range(0)));
  grainflow::FieldScratch scratch;  // as the run's part keeps it
  for (auto _ : state) {
    auto e = grainflow::energy_shells(b.f, b.cells, b.cells, 2 * b.cells, scratch);
    benchmark::DoNotOptimize(e.data());
  }
}
BENCHMARK(BM_FieldSpectrum)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);

// Peak: 16 independent chains of 8-wide FMAs, so that latency never stalls the FMA pipes.
void BM_PeakFma(benchmark::State& state) {
  constexpr int kLanes = 8 * 16;
  alignas(64) double a[kLanes];
  for (int l = 0; l < kLanes; ++l) a[l] = 1.0 + 1e-9 * l;
  const double b = 0.999999999, c = 1e-9;
  constexpr int kInner = 1000;
  for (auto _ : state) {
    for (int it = 0; it < kInner; ++it)
#pragma omp simd
      for (int l = 0; l < kLanes; ++l) a[l] = a[l] * b + c;
    benchmark::DoNotOptimize(a);
  }
  state.counters["flops_per_s"] =
      benchmark::Counter(2.0 * kLanes * kInner * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PeakFma);

// Triad a = b + s c over arrays of n doubles: 24 bytes moved per element (no write-allocate counted).
void BM_Triad(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 0.5;
  for (auto _ : state) {
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.counters["bytes_per_s"] = benchmark::Counter(
      24.0 * static_cast<double>(n) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Triad)->Arg(1 << 14)->Arg(1 << 18)->Arg(1 << 24);  // 384 KB (L2), 6 MB (L3), 384 MB (memory)

// What one core reads from memory in k sequential streams at once, 384 MB in all, each advanced
// a chunk of 512 elements at a time as the step's passes advance their grain arrays: whether the
// number of streams (about 25 in the force pass) or the core's misses in flight bounds a pass
// that streams from memory (docs/performance.md "The last fifth at 10^6 grains on one thread").
void BM_ReadStreams(benchmark::State& state) {
  const auto k = static_cast<std::size_t>(state.range(0));
  const std::size_t n = (std::size_t{48} << 20) / k;
  std::vector<std::vector<double>> in(k, std::vector<double>(n, 1.0));
  double total = 0.0;
  for (auto _ : state) {
    for (std::size_t lo = 0; lo < n; lo += 512) {
      const std::size_t m = std::min<std::size_t>(512, n - lo);
      alignas(64) double acc[512] = {};  // in L1: only the k streams come from memory
      for (std::size_t j = 0; j < k; ++j) {
        const double* __restrict s = in[j].data() + lo;
#pragma omp simd
        for (std::size_t i = 0; i < m; ++i) acc[i] += s[i];
      }
      total += acc[0];
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["read_bytes_per_s"] = benchmark::Counter(
      8.0 * static_cast<double>(n * k) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReadStreams)->Arg(2)->Arg(8)->Arg(24)->Arg(48)->Unit(benchmark::kMillisecond);

// The price of synchronisation, which sets how many parallel regions a time step can afford
// (docs/performance.md): a parallel region over a loop of n element-wise updates on `threads`
// threads, against the same loop alone (threads = 0); and a barrier inside one region.
void BM_ParallelRegion(benchmark::State& state) {
  const auto n = static_cast<long long>(state.range(0));
  const auto threads = static_cast<int>(state.range(1));
  std::vector<double> a(static_cast<std::size_t>(n), 1.0);
  double* pa = a.data();
  for (auto _ : state) {
    if (threads == 0) {
      for (long long i = 0; i < n; ++i) pa[i] += 1e-9;
    } else {
#pragma omp parallel for schedule(static) num_threads(threads)
      for (long long i = 0; i < n; ++i) pa[i] += 1e-9;
    }
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ParallelRegion)->Args({10000, 0})->Args({10000, 1})->Args({10000, 2})->Unit(benchmark::kMicrosecond);

void BM_Barrier(benchmark::State& state) {
  const auto threads = static_cast<int>(state.range(0));
  const long long barriers = 20000;
  for (auto _ : state) {
#pragma omp parallel num_threads(threads)
    for (long long r = 0; r < barriers; ++r) {
#pragma omp barrier
    }
  }
  // seconds per barrier (printed with an SI prefix: 2.7u is 2.7 us)
  state.counters["s_per_barrier"] =
      benchmark::Counter(static_cast<double>(barriers) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Barrier)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
