#pragma once
// What the subcommands of the command line share: exit statuses, the state-point flags of
// `run` and `bench`, and how each subcommand is registered. One file per subcommand
// (run_command.cpp, bench_command.cpp, sweep_command.cpp, db_command.cpp, fit_command.cpp,
// reproduce_command.cpp): its flags, then one call into the engine.
#include <CLI/CLI.hpp>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "grainflow/run/shear_run.hpp"
#include "grainflow/sweep/slurm_submit.hpp"

namespace grainflow::cli {

inline constexpr int kBadInput = 2;          // an InputError: bad flags or unreadable input
inline constexpr int kNumericalFailure = 3;  // a SimulationError: the run blew up
inline constexpr int kInterrupted = 130;     // SIGINT/SIGTERM: checkpointed, run again to resume

// A registered subcommand: run() is called when the user chose it.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// Flags shared by `run` and `bench`, each with its unit and range in the help text.
struct RunFlags {
  ShearRunSpec spec;
  long long n = 10000;
  std::string out = "run.json";
  std::string size_sampling = "quantiles";
  std::string grain_body = "disk";
  std::string size_law = "diameter";
  std::string preparation = to_string(ShearRunSpec{}.preparation);  // the spec's default, by name
  std::string damping = "per-pair";
  std::string dashpot = "clipped";
  double skin = std::numeric_limits<double>::quiet_NaN();  // none given: skin_for the state point
  bool quiet = false;
};
void add_state_point_flags(CLI::App& cmd, RunFlags& f);
// --N into the spec, then the spec's own validation (InputError naming the flag)
void finish_spec(RunFlags& f);
// progress messages on stderr, or none with --quiet
Progress progress_for(const RunFlags& f);

struct SweepFlags {
  std::string spec;
  std::string db;
  int threads = 1;
  bool threads_given = false;
  bool dry_run = false;
  double checkpoint_interval = 300.0;
  std::string checkpoint_dir;  // default: <db>.checkpoints
  std::string shard;
  bool slurm = false;
  SlurmRequest slurm_request;  // its spec, db, threads, interval and dry run are filled from the above
};
SweepFlags default_sweep_flags();
int sweep_command(const SweepFlags& f);

Command add_run_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
std::vector<Command> add_db_commands(CLI::App& app);
Command add_fit_command(CLI::App& app);
Command add_reproduce_command(CLI::App& app);

}  // namespace grainflow::cli
