#pragma once
// A sweep specification: a grid of (I, K) state points with the run settings they share, read
// from JSON and validated (unknown keys, ranges, duplicate points), expanded into jobs.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grainflow/sim/shear_run.hpp"

namespace grainflow {

struct SweepJob {
  ShearRunSpec spec;            // one seed of one state point (replicas are separate jobs)
  std::string key;              // canonical JSON of every parameter that changes the result
  double predicted_cost = 0.0;  // particle-steps (preparation + shear), see cost_model
};

struct SweepSpec {
  std::string name;
  std::string comment;
  std::vector<SweepJob> jobs;
};

// `source` names the file in messages. Throws InputError naming the key, value and range.
SweepSpec parse_sweep(const nlohmann::json& j, const std::string& source);
SweepSpec load_sweep(const std::string& path);

// The result-relevant parameters of a run, canonically ordered: the database key.
nlohmann::json job_parameters(const ShearRunSpec& s);

// Predicted particle-steps of a job: N (steps of compression + steps of shear), with
// dt = t_c(two d = 0.8 disks) / n_c, compression ~ 30 t_i (measured: 22-34 t_i) and the
// shear strain / (I dt). For a target-error run the upper bound max_strain is used.
double predicted_particle_steps(const ShearRunSpec& s);

}  // namespace grainflow
