// Micro-benchmarks of the engine's kernels on a sheared packing (Google Benchmark). The
// whole time step, against LAMMPS, is `grainflow bench` and tools/bench_vs_lammps.sh.
#include <benchmark/benchmark.h>

#include <memory>

#include "grainflow/sim/shear_run.hpp"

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

}  // namespace

BENCHMARK_MAIN();
