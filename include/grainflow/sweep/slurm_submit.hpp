#pragma once
// `grainflow sweep --slurm`: the plan of slurm_script.hpp made from a sweep and its databases,
// the scripts written, and the job array and its merge job submitted with sbatch (or, with
// nothing left to run, the shards merged here and now). This is the one place that shells out
// to Slurm's commands (squeue, sbatch, scontrol).
#include <functional>
#include <string>
#include <vector>

#include "grainflow/sweep/slurm_script.hpp"
#include "grainflow/sweep/sweep_spec.hpp"

namespace grainflow {

struct SlurmRequest {
  std::string spec_path;  // the sweep specification, as given (made absolute in the scripts)
  std::string db_path;    // the sweep's database, as given
  std::size_t tasks = 0;  // array tasks n (0: one per job)
  int threads = 1;        // per task
  SlurmTiming timing;
  int requeues = 3;
  std::string dir;  // scripts and logs (empty: <db without .json>.slurm)
  std::vector<std::string> sbatch_args;
  double checkpoint_interval_s = 300.0;
  bool dry_run = false;  // only write the scripts
};

struct SlurmSubmission {
  int status = 0;                  // 0, or 1 if sbatch refused a job
  std::string array_id, merge_id;  // the submitted jobs (empty if none were)
};

// Validates the request (InputError naming the flag), reads what the databases hold, writes
// array.sbatch and merge.sbatch and submits them; `say` receives each message for the user.
SlurmSubmission submit_slurm(const SweepSpec& sweep, const SlurmRequest& request,
                             const std::function<void(const std::string&)>& say);

}  // namespace grainflow
