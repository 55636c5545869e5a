#pragma once
// A sweep as a Slurm job array. Array task k runs shard k of n (shard.hpp) into a database of
// its own, so no two tasks write one file; it checkpoints, and Slurm's warning before the
// time limit makes it checkpoint, stop and requeue itself, so the rerun continues. A job that
// depends on the array merges the shard databases into the sweep's database. The time limits
// come from the cost model. Everything here is text from a plan (pure); the command line
// writes the scripts and submits them.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grainflow/sweep/sweep_spec.hpp"

namespace grainflow {

// how wall time is predicted from particle-steps
struct SlurmTiming {
  // particle-steps per second per thread; measured here: 1.7e7 (N = 1e4), 2.1e7 to 3.4e7 (N = 1e3)
  double rate = 1.5e7;
  double margin = 2.0;   // the prediction is multiplied by this
  double slack_s = 300;  // and this added: start-up, file system, a slow node
};

struct SlurmTask {
  std::size_t shard = 1;      // k of the plan's n; the array task id
  std::size_t jobs = 0;       // jobs still to run in it
  double particle_steps = 0;  // their predicted cost
  double time_limit_s = 0;    // from task_time_limit_s
};

struct SlurmPlan {
  std::string sweep_name;
  std::string binary;                       // grainflow, absolute
  std::string spec_path;                    // absolute
  std::string workdir;                      // the tasks' working directory (absolute)
  std::string db_path;                      // the sweep's database (absolute); shards write beside it
  std::vector<std::string> shard_db_paths;  // all n of them, shard 1 first (merged by the merge job)
  std::string log_dir;                      // absolute
  std::size_t shards = 1;                   // n
  std::vector<SlurmTask> tasks;             // the shards with work left, ascending; not empty
  int threads = 1;                          // --cpus-per-task, the thread budget of each task
  double checkpoint_interval_s = 300;
  int max_requeues = 3;                  // after a time-out; then the task stays TIMEOUT
  std::vector<std::string> sbatch_args;  // e.g. --partition=short, one #SBATCH line each
  std::string resubmit_command;          // printed when something is left to run
};

// The time limit of a task running jobs of these costs in a budget of `threads` threads, as
// the scheduler runs them: with no more jobs than threads, the largest on its share
// (threads / jobs, rounded down); with more, one thread each, within Graham's bound on list
// scheduling, sum / threads + (1 - 1 / threads) max. At timing.rate per thread (scaling
// assumed linear), times the margin, plus the slack; whole minutes.
double task_time_limit_s(const std::vector<double>& job_costs, int threads, const SlurmTiming& timing);

// The array tasks of a sweep split into n shards (shard.hpp): one per shard with jobs left,
// those completed neither in the sweep's database (`merged` records) nor in the shard's own
// (`own[k - 1]` records), each with its predicted cost and time limit.
std::vector<SlurmTask> slurm_tasks_left(const SweepSpec& sweep, std::size_t n, const nlohmann::json& merged,
                                        const std::vector<nlohmann::json>& own, int threads, const SlurmTiming& timing);

// Slurm's D-HH:MM:SS, rounded up to whole minutes
std::string slurm_time(double seconds);
// "1-3,5,7-8": Slurm's --array list of ascending ids
std::string array_ranges(const std::vector<std::size_t>& ids);
// one word for a POSIX shell
std::string shell_quote(const std::string& s);

std::string array_script(const SlurmPlan& plan);
std::string merge_script(const SlurmPlan& plan);

}  // namespace grainflow
