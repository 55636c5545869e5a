// `grainflow bench`: particle-steps per second of the time-step loop in a sheared steady state.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include "cli.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/core/version.hpp"
#include "grainflow/run/measurement_observer.hpp"
#include "grainflow/run/paper_measurements.hpp"
#include "grainflow/run/shear_loop.hpp"

namespace grainflow::cli {

namespace {

struct BenchFlags {
  RunFlags run;
  long long steps = 2000;
  double warm_strain = 0.5;
  int repeats = 5;
  bool json = false;
};

int bench_command(BenchFlags& b) {
  RunFlags& f = b.run;
  finish_spec(f);
  if (b.steps < 1) throw InputError("--steps", "must be >= 1");
  if (b.repeats < 1 || b.repeats > 1000) throw InputError("--repeats", "must be in [1, 1000]");
  if (!(b.warm_strain >= 0.0)) throw InputError("--warm-strain", "must be >= 0");
  nlohmann::json prep;
  auto sim = prepare_shear(f.spec, prep, progress_for(f));
  // reach a sheared state before timing
  const auto warm = static_cast<long long>(b.warm_strain / (f.spec.inertial_number * sim->dt()));
  sim->run_steps(warm);
  // the run's own measurement, timed apart: it samples on its plan and does nothing in between
  MeasurementPlan plan =
      plan_for(f.spec.inertial_number, f.spec.softness, sim->dt(), f.spec.samples_per_strain, f.spec.profile_bins);
  plan.tiles = f.spec.tiles;
  const std::unique_ptr<MeasurementSet> measurements = paper_measurements(*sim, plan);
  MeasurementSet& meas = *measurements;
  // the shear run's own loop, so that its steps keep the pair forces as a run's do
  MeasurementObserver observe(meas);
  ShearLoop loop;
  loop.add(observe);
  std::vector<double> rates;
  nlohmann::json phases = nlohmann::json::array();
  for (int r = 0; r < b.repeats; ++r) {
    sim->reset_phase_times();
    const auto builds0 = sim->list_builds();
    const double meas0 = meas.wall_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    loop.run(*sim, 0, b.steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(static_cast<double>(f.spec.n) * static_cast<double>(b.steps) / wall);
    const auto& pt = sim->phase_times();
    const double per = 1e6 / static_cast<double>(b.steps);
    phases.push_back({{"wall_s", wall},
                      {"us_per_step",
                       {{"neighbor", pt.neighbor * per},
                        {"forces", pt.forces * per},
                        {"integrate", pt.integrate * per},
                        {"pressure", pt.pressure * per},
                        {"measurement", (meas.wall_seconds() - meas0) * per}}},
                      {"list_builds", sim->list_builds() - builds0}});
  }
  std::vector<double> sorted = rates;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  nlohmann::json out = {{"N", f.spec.n},
                        {"I", f.spec.inertial_number},
                        {"K", f.spec.softness},
                        {"threads", f.spec.threads},
                        {"steps", b.steps},
                        {"repeats", b.repeats},
                        {"dt", sim->dt()},
                        {"particle_steps_per_s", median},
                        {"particle_steps_per_s_all", rates},
                        {"pairs_in_list", sim->pairs().pair_count()},
                        {"contacts", sim->forces().contacts},
                        {"repeat_detail", phases},
                        {"version", kVersion},
                        {"commit", kGitCommit}};
  if (b.json)
    std::cout << out.dump(2) << "\n";
  else
    std::printf("grainflow N=%zu I=%g K=%g threads=%d particle_steps_per_s=%.4g (median of %d)\n", f.spec.n,
                f.spec.inertial_number, f.spec.softness, f.spec.threads, median, b.repeats);
  return 0;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  auto b = std::make_shared<BenchFlags>();
  CLI::App* bench = app.add_subcommand("bench", "particle-steps per second in a sheared steady state");
  add_state_point_flags(*bench, b->run);
  bench->add_option("--steps", b->steps, "timed steps per repeat, >= 1")->capture_default_str();
  bench->add_option("--repeats", b->repeats, "timed repeats (the median is reported), in [1, 1000]")
      ->capture_default_str();
  bench->add_option("--warm-strain", b->warm_strain, "strain sheared before timing, >= 0")->capture_default_str();
  bench->add_flag("--json", b->json, "print the result as JSON");
  return {bench, [b] { return bench_command(*b); }};
}

}  // namespace grainflow::cli
