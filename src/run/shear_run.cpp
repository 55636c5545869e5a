#include "grainflow/run/shear_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "grainflow/core/input_error.hpp"
#include "grainflow/measure/steady_state.hpp"
#include "grainflow/run/finite_size.hpp"
#include "grainflow/run/run_record.hpp"
#include "grainflow/run/run_start.hpp"
#include "grainflow/run/shear_phase.hpp"
#include "grainflow/sim/snapshot.hpp"

namespace grainflow {

nlohmann::json run_shear(const ShearRunSpec& spec, const Progress& progress) {
  if (spec.counters) {  // a new run: nothing done yet (runs_done counts on)
    spec.counters->preparation_steps.store(0, std::memory_order_relaxed);
    spec.counters->shear_steps.store(0, std::memory_order_relaxed);
    spec.counters->shear_steps_max.store(0, std::memory_order_relaxed);
  }
  // start: this run's checkpoint resumed, or its packing prepared
  RunStart start = start_run(spec, progress);
  // shear until the strain or the target error is reached (an interruption throws, checkpointed)
  const ShearOutcome outcome = shear(spec, start, progress);
  if (spec.counters) spec.counters->runs_done.fetch_add(1, std::memory_order_relaxed);
  if (!spec.checkpoint.empty()) std::filesystem::remove(spec.checkpoint);  // the run is complete
  if (!spec.snapshot.empty()) write_snapshot(*start.sim, spec.snapshot);
  // finish: the record from the steady window
  return run_record(spec, start, outcome);
}

std::string result_warning(const nlohmann::json& record) {
  std::string w;
  const nlohmann::json h = record.value("homogeneity", nlohmann::json::object());
  if (h.value("homogeneous", true) == false) {
    w += "not homogeneous:";
    for (const auto& r : h.at("reasons")) {
      w += ' ';
      w += r.get<std::string>();
      w += ';';
    }
  }
  const nlohmann::json d =
      record.value("steady_state", nlohmann::json::object()).value("drift", nlohmann::json::object());
  if (d.value("stationary", true) == false) {
    if (!w.empty()) w += ' ';
    w.append("not stationary: the halves of the steady window differ in");
    for (const auto& [name, c] : d.at("halves").items())
      if (c.value("z", 0.0) >= d.value("threshold_z", kDriftZ)) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " %s (z = %.1f)", name.c_str(), c.value("z", 0.0));
        w += buf;
      }
    w += ";";
  }
  if (!w.empty()) w += " the paper's laws assume steady, homogeneous shear (docs/model.md \"Homogeneity\")";
  if (const nlohmann::json t = record.value("tile_memory", nlohmann::json::object());
      t.contains("first_sample_apart") && t.at("first_sample_apart").is_null()) {
    if (!w.empty()) w += "; ";
    char buf[220];
    std::snprintf(buf, sizeof buf,
                  "the tiled packing's copies never came apart (their correlation stayed at or above %g): no steady "
                  "window; run longer or with fewer tiles (docs/model.md section 11, \"Tiling\")",
                  t.value("apart_threshold", 0.0));
    w += buf;
  }
  if (const std::string small = too_small_reason(record); !small.empty()) {
    if (!w.empty()) w += "; ";
    w += small + ": its observables are partly the cell's (docs/model.md section 16)";
  }
  return w;
}

nlohmann::json run_replicas(const ShearRunSpec& spec, const Progress& progress) {
  if (spec.replicas < 1 || spec.replicas > 1000)
    throw InputError("--replicas", "must be in [1, 1000] (got " + std::to_string(spec.replicas) + ")");
  if (spec.replicas == 1) return run_shear(spec, progress);
  if (!spec.prepared_in.empty() || !spec.prepared_out.empty())
    throw InputError("--replicas", "replicas each make their own packing: drop --prepared-in/--prepared-out");
  std::vector<nlohmann::json> runs;
  for (int r = 0; r < spec.replicas; ++r) {
    ShearRunSpec one = spec;
    one.seed = spec.seed + static_cast<std::uint64_t>(r);
    if (progress) progress("replica " + std::to_string(r + 1) + " of " + std::to_string(spec.replicas));
    runs.push_back(run_shear(one, progress));
  }
  // the record of the first replica, with observables averaged over replicas: the scatter
  // between independent seeds is the error bar, beside the runs' own errors combined
  nlohmann::json out = runs.front();
  const double R = static_cast<double>(runs.size());
  for (auto& [key, first] : runs.front()["observables"].items()) {
    double sum = 0.0, sum2 = 0.0, block = 0.0;
    int n = 0;
    for (const auto& run : runs) {
      const auto& e = run["observables"][key];
      if (e["value"].is_null()) continue;
      const double v = e["value"].get<double>();
      sum += v;
      sum2 += v * v;
      if (!e["stderr"].is_null()) block += e["stderr"].get<double>() * e["stderr"].get<double>();
      ++n;
    }
    nlohmann::json& o = out["observables"][key];
    if (n < 2) {
      o = {{"value", nullptr}, {"stderr", nullptr}, {"n_eff", n}};
      continue;
    }
    const double mean = sum / n;
    const double var = std::max(0.0, (sum2 - n * mean * mean) / (n - 1));
    // the scatter of R values is known to 1/sqrt(2 (R - 1)): 25% at R = 8
    o = {{"value", mean},
         {"stderr", std::sqrt(var / n)},
         {"n_eff", n},
         {"reliable", n >= 8},
         {"run_stderr_of_mean", std::sqrt(block) / n}};
    (void)first;
  }
  out["replicas"] = nlohmann::json::array();
  for (const auto& run : runs)
    out["replicas"].push_back({{"seed", run["parameters"]["seed"]},
                               {"observables", run["observables"]},
                               {"wall_s", run["wall_s"]},
                               {"steady_state", run["steady_state"]}});
  out["replica_note"] = "observables: mean and standard error over " + std::to_string(runs.size()) +
                        " seeds; pdfs, psi, profile and series are those of the first replica";
  double wall = 0.0;
  for (const auto& run : runs) wall += run["wall_s"].get<double>();
  out["wall_s"] = wall;
  (void)R;
  return out;
}

}  // namespace grainflow
