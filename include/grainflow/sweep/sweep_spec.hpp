#pragma once
// A sweep specification: a grid of (I, K) state points with the run settings they share, read
// from JSON and validated (unknown keys, ranges, duplicate points), expanded into jobs.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grainflow/run/shear_run.hpp"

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

// Predicted particle-steps of a job: N (steps of preparation + steps of shear), the preparation's
// time in t_i by its method (predicted_preparation_steps says how it was measured) at its own
// step, and the shear strain / (I dt) with dt = t_c(two d = 0.8 disks) / n_c. For a
// target-error run the upper bound max_strain is used; a run from a saved packing
// (prepared_in) has no preparation.
double predicted_particle_steps(const ShearRunSpec& s);
// its two parts, in steps
double predicted_preparation_steps(const ShearRunSpec& s);
double predicted_shear_steps(const ShearRunSpec& s);

}  // namespace grainflow
