// `grainflow reproduce`: the paper's reproduction in one command: the sweep (resumable), the
// fit, a snapshot for Fig. 1a, and the figures, all under results/<grid>*.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/fit/paper_laws.hpp"
#include "grainflow/sim/state_io.hpp"
#include "grainflow/sweep/results_database.hpp"
#include "grainflow/sweep/sweep_spec.hpp"

namespace grainflow::cli {

namespace {

struct ReproduceFlags {
  std::string grid = "quick";
  int threads = std::max(1, omp_get_num_procs());
  std::string source_dir = GRAINFLOW_SOURCE_DIR;
};

int reproduce_command(const ReproduceFlags& f) {
  if (f.grid != "quick" && f.grid != "paper" && f.grid != "smoke")
    throw InputError("--grid", "must be quick, paper or smoke (got " + f.grid + ")");
  const std::string base = "results/" + f.grid;
  std::filesystem::create_directories(base + "/figures");
  SweepFlags sf = default_sweep_flags();
  sf.spec = f.source_dir + "/sweeps/" + f.grid + ".json";
  sf.db = base + ".json";
  sf.threads = f.threads;
  const int swept = sweep_command(sf);
  if (swept == kInterrupted) return swept;  // interrupted: nothing to fit yet
  // the fit: table on stdout and in results/<grid>/fit-table.txt, JSON beside the database
  const nlohmann::json fit = fit_paper_laws(ResultsDatabase(sf.db).read(), 1000);
  const std::string table = fit_table(fit);
  std::cout << table;
  write_file_atomically(base + "/fit-table.txt", table, "fit table");
  write_file_atomically(base + "-fit.json", fit.dump(2) + "\n", "fit");
  // a snapshot of one state point for Fig. 1a (the paper's: I = 0.01, K = 1e-3), made once
  const SweepSpec sweep = load_sweep(sf.spec);
  const std::string snapshot = base + "/snapshot.xyz";
  if (!std::filesystem::exists(snapshot)) {
    ShearRunSpec s;
    s.inertial_number = 0.01;
    s.softness = 1e-3;
    s.n = sweep.jobs.empty() ? 1000 : sweep.jobs.front().spec.n;
    s.strain = 2.0;
    s.threads = f.threads;
    s.snapshot = snapshot;
    std::fprintf(stderr, "grainflow reproduce: snapshot of I = 0.01, K = 1e-3 for Fig. 1a\n");
    write_file_atomically(base + "/snapshot-run.json", run_shear(s).dump(1), "snapshot");
  }
  const std::string cmd = "/usr/bin/python3 '" + f.source_dir + "/tools/figures.py' '" + sf.db + "' --fit '" + base +
                          "-fit.json' --snapshot '" + snapshot + "' --out '" + base + "/figures'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "grainflow reproduce: the figures failed (%s)\n", cmd.c_str());
    return 1;
  }
  return swept;
}

}  // namespace

Command add_reproduce_command(CLI::App& app) {
  auto f = std::make_shared<ReproduceFlags>();
  CLI::App* repro = app.add_subcommand("reproduce", "the paper's reproduction: sweep, fit, snapshot and figures");
  repro->add_option("--grid", f->grid, "quick (about 20 min on 2 cores), paper (days), or smoke")
      ->capture_default_str();
  repro->add_option("--threads", f->threads, "thread budget, in [1, 1024]")->capture_default_str();
  repro->add_option("--source-dir", f->source_dir, "where sweeps/ and tools/ are")->capture_default_str();
  return {repro, [f] { return reproduce_command(*f); }};
}

}  // namespace grainflow::cli
