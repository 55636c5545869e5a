// `grainflow reproduce`: the paper's reproduction in one command: the sweep (resumable), the
// fit, a snapshot for Fig. 1a and the figures, all into the user's own results/<grid>*, then
// the comparison of those records with the committed reference, results/reference/<grid>.json.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/fit/compare.hpp"
#include "grainflow/fit/paper_laws.hpp"
#include "grainflow/sim/state_io.hpp"
#include "grainflow/sweep/results_database.hpp"
#include "grainflow/sweep/sweep_spec.hpp"

namespace grainflow::cli {

namespace {

// the source tree this binary was built from, or, installed without it, the package's data
// beside the binary (<prefix>/bin/grainflow -> <prefix>/share/grainflow)
std::string default_source_dir() {
  namespace fs = std::filesystem;
  if (fs::exists(std::string(GRAINFLOW_SOURCE_DIR) + "/sweeps")) return GRAINFLOW_SOURCE_DIR;
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  return ec ? std::string(GRAINFLOW_SOURCE_DIR) : (exe.parent_path().parent_path() / "share/grainflow").string();
}

struct ReproduceFlags {
  std::string grid = "quick";
  int threads = std::max(1, omp_get_num_procs());
  std::string results = "results";  // the user's own database, fit and figures go here
  std::string reference;            // default: <source>/results/reference/<grid>.json
  std::string source_dir = default_source_dir();
};

// whether `path` is, or lies under, `dir` (both need not exist)
bool is_under(const std::filesystem::path& path, const std::filesystem::path& dir) {
  const auto p = std::filesystem::weakly_canonical(path), d = std::filesystem::weakly_canonical(dir);
  auto [end, _] = std::mismatch(d.begin(), d.end(), p.begin(), p.end());
  return end == d.end();
}

int reproduce_command(const ReproduceFlags& f) {
  namespace fs = std::filesystem;
  if (f.grid != "quick" && f.grid != "paper" && f.grid != "smoke")
    throw InputError("--grid", "must be quick, paper or smoke (got " + f.grid + ")");
  const std::string reference =
      f.reference.empty() ? f.source_dir + "/results/reference/" + f.grid + ".json" : f.reference;
  // the committed reference is only read: never written into, never resumed from
  const std::string base = f.results + "/" + f.grid;
  if (is_under(f.results, f.source_dir + "/results/reference") ||
      fs::weakly_canonical(base + ".gfdb") == fs::weakly_canonical(reference))
    throw InputError("--results", f.results + " holds the committed reference; give a folder of your own");
  SweepFlags sf = default_sweep_flags();
  sf.spec = f.source_dir + "/sweeps/" + f.grid + ".json";
  sf.db = base + ".gfdb";
  // beside the figures, so that the paper grid's unfinished jobs can be committed with its
  // records and resumed in another clone (results/paper/README.md)
  sf.checkpoint_dir = base + "/checkpoints";
  sf.threads = f.threads;
  std::fprintf(stderr,
               "grainflow reproduce: the %s grid into %s (your own database; the fit and figures in %s/), "
               "then compared with the committed reference %s\n",
               f.grid.c_str(), sf.db.c_str(), base.c_str(), reference.c_str());
  fs::create_directories(base + "/figures");
  const int swept = sweep_command(sf);
  if (swept == kInterrupted) return swept;  // interrupted: nothing to fit yet
  // the fit: table on stdout and in <results>/<grid>/fit-table.txt, JSON beside the database
  const nlohmann::json db = read_existing_database(sf.db, "--results", RecordParts::fit);
  const nlohmann::json fit = fit_paper_laws(db, 1000);
  const std::string table = fit_table(fit);
  std::cout << table;
  write_file_atomically(base + "/fit-table.txt", table, "fit table");
  write_file_atomically(base + "-fit.json", fit.dump(2) + "\n", "fit");
  // a snapshot of one state point for Fig. 1a (the paper's: I = 0.01, K = 1e-3), made once
  const SweepSpec sweep = load_sweep(sf.spec);
  const std::string snapshot = base + "/snapshot.xyz";
  if (!fs::exists(snapshot)) {
    ShearRunSpec s;
    s.inertial_number = 0.01;
    s.softness = 1e-3;
    if (!sweep.jobs.empty()) {  // the sweep's cell, step and preparation; its run length is not a snapshot's
      const ShearRunSpec& job = sweep.jobs.front().spec;
      s.n = job.n;
      s.steps_per_collision = job.steps_per_collision;
      s.preparation = job.preparation;
    } else {
      s.n = 1000;
    }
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
  // the check: these records against the committed reference (`grainflow db compare`)
  if (!fs::exists(reference)) {
    std::fprintf(stderr, "grainflow reproduce: no committed reference %s to compare with\n", reference.c_str());
    return swept;
  }
  const nlohmann::json c = compare_databases(read_existing_database(reference, "--reference", RecordParts::fit), db);
  const std::string report = compare_report(c, reference, sf.db);
  write_file_atomically(base + "/compare.txt", report, "comparison");
  std::cout << "\nyour records against the committed reference (also in " << base << "/compare.txt)\n" << report;
  return swept;
}

}  // namespace

Command add_reproduce_command(CLI::App& app) {
  auto f = std::make_shared<ReproduceFlags>();
  CLI::App* repro = app.add_subcommand("reproduce", "the paper's reproduction: sweep, fit, snapshot and figures");
  repro
      ->add_option("--grid", f->grid,
                   "quick (about 4 min on 2 cores), paper (9 to 10 h, continued from the committed results/paper), or "
                   "smoke (under a minute)")
      ->capture_default_str();
  repro->add_option("--threads", f->threads, "thread budget, in [1, 1024]")->capture_default_str();
  repro->add_option("--results", f->results, "your folder for the database, fit, figures and comparison")
      ->capture_default_str();
  repro->add_option("--reference", f->reference,
                    "database to compare with at the end (default: <source-dir>/results/reference/<grid>.json)");
  repro->add_option("--source-dir", f->source_dir, "where sweeps/ and tools/ are")->capture_default_str();
  return {repro, [f] { return reproduce_command(*f); }};
}

}  // namespace grainflow::cli
