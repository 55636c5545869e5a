// grainflow command line: `run` one state point, `bench` the time-step loop.
#include <omp.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/stop_request.hpp"
#include "grainflow/core/version.hpp"
#include "grainflow/fit/paper_laws.hpp"
#include "grainflow/sim/flow_measurement.hpp"
#include "grainflow/sim/shear_run.hpp"
#include "grainflow/sim/state_io.hpp"
#include "grainflow/sweep/results_database.hpp"
#include "grainflow/sweep/scheduler.hpp"
#include "grainflow/sweep/shard.hpp"
#include "grainflow/sweep/slurm_script.hpp"
#include "grainflow/sweep/sweep_spec.hpp"

namespace {

using grainflow::ShearRunSpec;

constexpr int kBadInput = 2;

struct RunFlags {
  ShearRunSpec spec;
  long long n = 10000;
  std::string out = "run.json";
  std::string size_sampling = "quantiles";
  bool quiet = false;
};

// Flags shared by `run` and `bench`, each with its unit and range in the help text.
void add_state_point_flags(CLI::App& cmd, RunFlags& f) {
  ShearRunSpec& s = f.spec;
  cmd.add_option("--I", s.inertial_number, "inertial number I = gammadot d sqrt(rho/P), in (0, 1] (the dense regime)")
      ->capture_default_str();
  cmd.add_option("--K", s.softness, "softness K = P d / k_n, in (0, 0.01], with I sqrt(K) <= 0.05 (rigid grains)")
      ->capture_default_str();
  cmd.add_option("--N", f.n, "number of disks, in [2, 1e7]")->capture_default_str();
  cmd.add_option("--seed", s.seed, "random seed of the packing, >= 0")->capture_default_str();
  cmd.add_option("--threads", s.threads, "OpenMP threads for this run, in [1, 1024]")->capture_default_str();
  cmd.add_option("--nc", s.steps_per_collision,
                 "time steps per collision of the two smallest grains (dt = t_c/nc), in [5, 1e5]")
      ->capture_default_str();
  cmd.add_option("--skin", s.skin, "Verlet skin [d], in (0, 2]")->capture_default_str();
  cmd.add_option("--e", s.restitution, "normal restitution coefficient, in [0.14, 1]")->capture_default_str();
  cmd.add_option("--mu", s.friction, "Coulomb friction coefficient, in [0, 10]")->capture_default_str();
  cmd.add_option("--kt-ratio", s.kt_over_kn, "tangential/normal stiffness k_t/k_n, in [0, 1]")->capture_default_str();
  cmd.add_option("--polydispersity", s.polydispersity,
                 "diameters uniform in d (1 - w, 1 + w); w in [0, 0.9], size ratio (1+w)/(1-w)")
      ->capture_default_str();
  cmd.add_option("--size-sampling", f.size_sampling,
                 "how the N diameters sample the uniform law: quantiles (the same sizes for every seed) or "
                 "independent (i.i.d. draws)")
      ->capture_default_str();
  cmd.add_option("--max-overlap", s.max_overlap,
                 "blow-up limit: an overlap above this fraction of the smaller diameter stops the run, in (0, 1]")
      ->capture_default_str();
  cmd.add_option("--pressure-response", s.response_strain,
                 "response time of the height control [strain units], in (0, 1000]")
      ->capture_default_str();
  cmd.add_option("--prepared-in", s.prepared_in,
                 "reuse a packing saved by --prepared-out (same N, K, seed, contact law)");
  cmd.add_option("--prepared-out", s.prepared_out, "save the compressed packing (JSON) for reuse");
  cmd.add_flag("--quiet", f.quiet, "no progress messages on stderr");
}

void finish_spec(RunFlags& f) {
  if (f.n < 2 || f.n > 10000000)
    throw grainflow::InputError("--N", "must be in [2, 1e7] grains (got " + std::to_string(f.n) + ")");
  f.spec.n = static_cast<std::size_t>(f.n);
  f.spec.size_sampling = grainflow::size_sampling_from_string(f.size_sampling, "--size-sampling");
  f.spec.validate();
}

grainflow::Progress progress_for(const RunFlags& f) {
  if (f.quiet) return {};
  return [](const std::string& s) { std::fprintf(stderr, "grainflow: %s\n", s.c_str()); };
}

int run_command(RunFlags& f) {
  finish_spec(f);
  grainflow::require_writable(f.out, "--out");  // refuse before any work, leave nothing behind
  if (!f.spec.snapshot.empty()) grainflow::require_writable(f.spec.snapshot, "--snapshot");
  if (f.spec.failure_state.empty()) f.spec.failure_state = f.out + ".failed-state.json";  // if it blows up
  const nlohmann::json result = grainflow::run_replicas(f.spec, progress_for(f));
  grainflow::write_file_atomically(f.out, result.dump(2) + "\n", "--out");
  if (!f.quiet) {
    const auto& o = result["observables"];
    std::string line;
    for (const char* k : {"F", "dv_over_gd", "A", "Psi_gd", "mu_eff", "phi", "Z", "sigma_yy_over_P"}) {
      const auto& e = o[k];
      char buf[96];
      if (e["value"].is_null())
        std::snprintf(buf, sizeof buf, " %s = n/a", k);
      else if (e["stderr"].is_null())
        std::snprintf(buf, sizeof buf, " %s = %.4g", k, e["value"].get<double>());
      else  // an error the record calls approximate (too few independent samples) is marked so
        std::snprintf(buf, sizeof buf, " %s = %.4g +- %.2g%s", k, e["value"].get<double>(), e["stderr"].get<double>(),
                      e.value("reliable", true) ? "" : " (approx.)");
      line += buf;
    }
    std::fprintf(stderr, "grainflow: wrote %s:%s; %.3g particle-steps/s\n", f.out.c_str(), line.c_str(),
                 result["particle_steps_per_s"].get<double>());
  }
  if (const std::string w = grainflow::result_warning(result); !w.empty())
    std::fprintf(stderr, "grainflow: warning: %s\n", w.c_str());
  return 0;
}

struct BenchFlags {
  long long steps = 2000;
  double warm_strain = 0.5;
  int repeats = 5;
  bool json = false;
};

int bench_command(RunFlags& f, const BenchFlags& b) {
  finish_spec(f);
  if (b.steps < 1) throw grainflow::InputError("--steps", "must be >= 1");
  if (b.repeats < 1 || b.repeats > 1000) throw grainflow::InputError("--repeats", "must be in [1, 1000]");
  if (!(b.warm_strain >= 0.0)) throw grainflow::InputError("--warm-strain", "must be >= 0");
  nlohmann::json prep;
  auto sim = grainflow::prepare_shear(f.spec, prep, progress_for(f));
  // reach a sheared state before timing
  const auto warm = static_cast<long long>(b.warm_strain / (f.spec.inertial_number * sim->dt()));
  sim->run_steps(warm);
  // the run's own measurement, timed apart: it samples on its plan and does nothing in between
  grainflow::FlowMeasurement meas(*sim, grainflow::plan_for(f.spec.inertial_number, f.spec.softness, sim->dt(),
                                                            f.spec.samples_per_strain, f.spec.profile_bins));
  std::vector<double> rates;
  nlohmann::json phases = nlohmann::json::array();
  for (int r = 0; r < b.repeats; ++r) {
    sim->reset_phase_times();
    const auto builds0 = sim->list_builds();
    const double meas0 = meas.wall_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < b.steps; ++k) {
      sim->step();
      meas.after_step(*sim);
    }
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
                        {"version", grainflow::kVersion},
                        {"commit", grainflow::kGitCommit}};
  if (b.json)
    std::cout << out.dump(2) << "\n";
  else
    std::printf("grainflow N=%zu I=%g K=%g threads=%d particle_steps_per_s=%.4g (median of %d)\n", f.spec.n,
                f.spec.inertial_number, f.spec.softness, f.spec.threads, median, b.repeats);
  return 0;
}

struct SlurmFlags {
  bool on = false;
  std::size_t tasks = 0;  // 0: one array task per job
  grainflow::SlurmTiming timing;
  int requeues = 3;
  std::string dir;
  std::vector<std::string> sbatch_args;
};

struct SweepFlags {
  std::string spec;
  std::string db;
  int threads = std::max(1, omp_get_num_procs());
  bool threads_given = false;
  bool dry_run = false;
  double checkpoint_interval = 300.0;
  std::string shard;
  SlurmFlags slurm;
};

void merge_into(grainflow::ResultsDatabase& dest, const std::string& src) {
  const std::size_t taken = dest.merge_from(grainflow::read_database(src));
  std::fprintf(stderr, "grainflow db: merged %zu records of %s into %s\n", taken, src.c_str(), dest.path().c_str());
}

// a command's standard output (its standard error goes to ours), and its exit status
int capture(const std::string& cmd, std::string& out) {
  out.clear();
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, got);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// #SBATCH lines are not parsed by a shell: their paths must not need quoting
void require_plain_path(const std::string& path, const std::string& field) {
  if (path.find_first_of(" \t\n'\"$`\\") != std::string::npos)
    throw grainflow::InputError(field, "Slurm directives cannot hold spaces or quotes in paths (got " + path + ")");
}

// `sweep --slurm`: the shards with work left as a job array, and a merge job after it
int slurm_command(const SweepFlags& f, const grainflow::SweepSpec& sweep, const std::string& db) {
  namespace fs = std::filesystem;
  using grainflow::InputError;
  const SlurmFlags& s = f.slurm;
  if (!f.shard.empty()) throw InputError("--shard", "not with --slurm, which gives each array task its shard");
  const int threads = f.threads_given ? f.threads : 1;
  if (threads < 1 || threads > 1024) throw InputError("--threads", "must be in [1, 1024]");
  const std::size_t n = s.tasks == 0 ? sweep.jobs.size() : s.tasks;
  grainflow::check_shard_count(n, sweep.jobs.size(), "--slurm-tasks");
  if (!(s.timing.rate > 0.0 && std::isfinite(s.timing.rate)))
    throw InputError("--slurm-rate", "must be a positive number of particle-steps per second per thread");
  if (!(s.timing.margin >= 1.0 && s.timing.margin <= 100.0)) throw InputError("--slurm-margin", "must be in [1, 100]");
  if (s.requeues < 0 || s.requeues > 100) throw InputError("--slurm-requeues", "must be in [0, 100]");

  grainflow::SlurmPlan p;
  p.sweep_name = sweep.name;
  p.binary = fs::canonical("/proc/self/exe").string();
  p.spec_path = fs::canonical(f.spec).string();
  p.workdir = fs::current_path().string();
  p.db_path = fs::absolute(db).lexically_normal().string();
  const std::string stem = p.db_path.ends_with(".json") ? p.db_path.substr(0, p.db_path.size() - 5) : p.db_path;
  const fs::path dir = fs::absolute(s.dir.empty() ? stem + ".slurm" : s.dir).lexically_normal();
  p.log_dir = (dir / "logs").string();
  require_plain_path(p.workdir, "working directory");
  require_plain_path(p.log_dir, "--slurm-dir");
  p.shards = n;
  p.threads = threads;
  p.checkpoint_interval_s = f.checkpoint_interval;
  p.max_requeues = s.requeues;
  p.sbatch_args = s.sbatch_args;
  // the same command again, with everything that fixes the partition spelled out
  p.resubmit_command = p.binary + " sweep " + p.spec_path + " --slurm --db " + p.db_path + " --slurm-tasks " +
                       std::to_string(n) + " --threads " + std::to_string(threads) + " --slurm-dir " + dir.string();
  for (const std::string& a : s.sbatch_args) p.resubmit_command += " --slurm-arg=" + a;

  // the work left per shard: jobs completed neither in the sweep's database nor in the shard's
  std::vector<nlohmann::json> own;
  for (std::size_t k = 1; k <= n; ++k) {
    p.shard_db_paths.push_back(grainflow::shard_db_path(p.db_path, {k, n}));
    own.push_back(grainflow::read_database(p.shard_db_paths.back())["records"]);
  }
  p.tasks =
      grainflow::slurm_tasks_left(sweep, n, grainflow::read_database(p.db_path)["records"], own, threads, s.timing);
  std::size_t left = 0;
  for (const auto& t : p.tasks) left += t.jobs;
  auto say = [](const std::string& m) { std::fprintf(stderr, "grainflow sweep --slurm: %s\n", m.c_str()); };
  say(std::to_string(sweep.jobs.size()) + " jobs in " + std::to_string(n) + " shards; " + std::to_string(left) +
      " jobs left to run, in " + std::to_string(p.tasks.size()) + " array tasks of " + std::to_string(threads) +
      " thread(s)");
  if (p.tasks.empty()) {
    // nothing to run: fold in what the shards hold (a merge job that never ran), here and now
    grainflow::ResultsDatabase dest(p.db_path);
    for (const std::string& path : p.shard_db_paths)
      if (fs::exists(path)) merge_into(dest, path);
    say("every job is completed; " + p.db_path + " holds them all");
    return 0;
  }
  if (!f.dry_run) {
    // a second array for the same shards would run them twice at once
    std::string queued;
    const std::string names = "grainflow-" + sweep.name + ",grainflow-" + sweep.name + "-merge";
    if (capture("squeue --me --noheader --format=%i --name=" + names, queued) == 0 && !queued.empty())
      throw InputError("--slurm", "jobs of sweep " + sweep.name + " are still queued or running (" +
                                      queued.substr(0, queued.find('\n')) +
                                      " ...); wait for them or scancel them, then submit again");
  }
  fs::create_directories(p.log_dir);
  const std::string array_path = (dir / "array.sbatch").string(), merge_path = (dir / "merge.sbatch").string();
  grainflow::write_file_atomically(array_path, grainflow::array_script(p), "--slurm-dir");
  grainflow::write_file_atomically(merge_path, grainflow::merge_script(p), "--slurm-dir");
  for (const auto& t : p.tasks) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  shard %zu: %zu jobs, %.3g particle-steps, time limit %s", t.shard, t.jobs,
                  t.particle_steps, grainflow::slurm_time(t.time_limit_s).c_str());
    say(buf);
  }
  if (f.dry_run) {
    say("wrote " + array_path + " and " + merge_path + "; submit them with\n  id=$(sbatch --parsable " + array_path +
        ")\n  sbatch --dependency=afterany:$id " + merge_path);
    return 0;
  }
  std::string out;
  if (capture("sbatch --parsable " + grainflow::shell_quote(array_path), out) != 0 || out.empty()) {
    say("sbatch refused " + array_path + " (its message is above); nothing was submitted");
    return 1;
  }
  const std::string array_id = out.substr(0, out.find_first_of(";\n"));
  // the array asked for the longest limit; each task gets its own, so the scheduler can backfill
  // (unless the user set the time limit with --slurm-arg: theirs holds)
  const bool user_time = std::any_of(s.sbatch_args.begin(), s.sbatch_args.end(), [](const std::string& a) {
    return a.starts_with("--time") || a.starts_with("-t");
  });
  double longest = 0.0;
  for (const auto& t : p.tasks) longest = std::max(longest, t.time_limit_s);
  for (const auto& t : p.tasks)
    if (!user_time && t.time_limit_s < longest &&
        capture("scontrol update JobId=" + array_id + "_" + std::to_string(t.shard) +
                    " TimeLimit=" + grainflow::slurm_time(t.time_limit_s),
                out) != 0)
      say("could not lower the time limit of task " + std::to_string(t.shard) + "; it keeps the longest");
  if (capture("sbatch --parsable --dependency=afterany:" + array_id + " " + grainflow::shell_quote(merge_path), out) !=
          0 ||
      out.empty()) {
    say("sbatch refused the merge job " + merge_path + "; after the array, merge with\n  sbatch " + merge_path);
    return 1;
  }
  const std::string merge_id = out.substr(0, out.find_first_of(";\n"));
  std::vector<std::size_t> ids;
  for (const auto& t : p.tasks) ids.push_back(t.shard);
  say("submitted array job " + array_id + " (tasks " + grainflow::array_ranges(ids) + ") and merge job " + merge_id +
      "; logs in " + p.log_dir + ", results in " + p.db_path);
  std::printf("%s %s\n", array_id.c_str(), merge_id.c_str());
  return 0;
}

int sweep_command(const SweepFlags& f) {
  grainflow::SweepSpec sweep = grainflow::load_sweep(f.spec);
  const std::string db = f.db.empty() ? "results/" + sweep.name + ".json" : f.db;
  if (f.slurm.on) return slurm_command(f, sweep, db);
  grainflow::SweepOptions opt;
  opt.threads = f.threads;
  opt.db_path = db;
  if (!f.shard.empty()) {
    // one shard of the sweep, into its own database beside the sweep's, skipping what that holds
    const grainflow::ShardId id = grainflow::parse_shard(f.shard, sweep.jobs.size());
    sweep = grainflow::shard_of(sweep, id);
    opt.db_path = grainflow::shard_db_path(db, id);
    opt.done_db_paths = {db};
  }
  opt.dry_run = f.dry_run;
  opt.checkpoint_interval_s = f.checkpoint_interval;
  opt.progress = [](const std::string& s) { std::fprintf(stderr, "grainflow sweep: %s\n", s.c_str()); };
  const grainflow::SweepReport rep = grainflow::run_sweep(sweep, opt);
  if (rep.interrupted > 0) {
    std::fprintf(
        stderr,
        "grainflow sweep: interrupted: %zu jobs completed, %zu stopped (their checkpoints are in %s.checkpoints); "
        "the database is consistent. Run the same command again to resume.\n",
        rep.completed, rep.interrupted, opt.db_path.c_str());
    return 130;
  }
  if (!rep.db_error.empty()) {
    std::fprintf(stderr,
                 "grainflow: error: %s; %zu finished result(s) could not be saved and %zu job(s) were not started; "
                 "the database keeps every record saved before. Free space and run the same command again.\n",
                 rep.db_error.c_str(), rep.unsaved, rep.not_started);
    return kBadInput;
  }
  if (!f.dry_run)
    std::fprintf(
        stderr,
        "grainflow sweep: %s: %zu jobs, %zu skipped (done before), %zu completed, %zu failed; makespan %.1f s, "
        "scheduling efficiency %.3f (job thread-time / (makespan x %d threads))\n",
        opt.db_path.c_str(), rep.jobs, rep.skipped, rep.completed, rep.failed, rep.makespan_s, rep.efficiency,
        opt.threads);
  return rep.failed > 0 ? 1 : 0;
}

struct DbFlags {
  std::string db, key, out, spec;
  std::vector<std::string> sources;
};

// one line per record: status, state point, seed, and the paper's observables
int db_list(const DbFlags& f) {
  const nlohmann::json db = grainflow::ResultsDatabase(f.db).read();
  std::size_t k = 0;
  for (auto it = db["records"].begin(); it != db["records"].end(); ++it, ++k) {
    const auto& r = it.value();
    const auto& p = r["parameters"];
    std::printf("%3zu %-9s I=%-7g K=%-7g N=%-6zu seed=%-3llu", k, r.value("status", "?").c_str(), p["I"].get<double>(),
                p["K"].get<double>(), p["N"].get<std::size_t>(), p["seed"].get<unsigned long long>());
    if (grainflow::is_completed(r))
      for (const char* o : {"F", "dv_over_gd", "A", "Psi_gd", "mu_eff"}) {
        const auto& e = r["result"]["observables"][o];
        if (e["value"].is_null())
          std::printf(" %s=n/a", o);
        else
          std::printf(" %s=%.4g", o, e["value"].get<double>());
      }
    else
      std::printf(" error: %s", r.value("error", "").c_str());
    std::printf("\n");
  }
  return 0;
}

int db_show(const DbFlags& f) {
  const nlohmann::json db = grainflow::ResultsDatabase(f.db).read();
  std::size_t k = 0;
  for (auto it = db["records"].begin(); it != db["records"].end(); ++it, ++k)
    if (it.key() == f.key || std::to_string(k) == f.key) {
      std::cout << it.value().dump(2) << "\n";
      return 0;
    }
  throw grainflow::InputError("KEY", "no record " + f.key + " in " + f.db + " (give an index from `db list` or a key)");
}

// fold the sources into DEST; with --spec, then list the sweep's jobs DEST does not hold completed
int db_merge(const DbFlags& f) {
  const grainflow::SweepSpec sweep = f.spec.empty() ? grainflow::SweepSpec{} : grainflow::load_sweep(f.spec);
  for (const std::string& src : f.sources)  // a missing source is a typo, not an empty database
    if (!std::filesystem::exists(src)) throw grainflow::InputError("SOURCES", "no database " + src);
  grainflow::ResultsDatabase dest(f.db);
  for (const std::string& src : f.sources) merge_into(dest, src);
  if (f.spec.empty()) return 0;
  const nlohmann::json records = dest.read()["records"];
  std::size_t left = 0;
  for (const grainflow::SweepJob& j : sweep.jobs) {
    if (grainflow::holds_completed(records, j.key)) continue;
    ++left;
    std::fprintf(stderr, "grainflow db: not completed: I=%g K=%g N=%zu seed=%llu: %s\n", j.spec.inertial_number,
                 j.spec.softness, j.spec.n, static_cast<unsigned long long>(j.spec.seed),
                 records.contains(j.key) ? ("failed: " + records[j.key].value("error", "")).c_str() : "no record");
  }
  std::fprintf(stderr, "grainflow db: %s holds %zu of the %zu jobs of %s completed\n", f.db.c_str(),
               sweep.jobs.size() - left, sweep.jobs.size(), f.spec.c_str());
  return left > 0 ? 1 : 0;
}

int db_export_csv(const DbFlags& f) {
  const nlohmann::json db = grainflow::ResultsDatabase(f.db).read();
  const std::vector<std::string> obs = {"F",
                                        "F_abs",
                                        "mean_abs_fy",
                                        "beta",
                                        "dv_over_gd",
                                        "A",
                                        "da_over_dgd2",
                                        "Psi_gd",
                                        "mu_eff",
                                        "phi",
                                        "Z",
                                        "sigma_yy_over_P",
                                        "granular_temperature",
                                        "sliding_fraction"};
  std::string csv = "I,K,N,seed,strain,status";
  for (const auto& o : obs) csv += "," + o + "," + o + "_stderr";
  csv += "\n";
  for (const auto& r : db["records"]) {
    const auto& p = r["parameters"];
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%zu,%llu,%.17g,%s", p["I"].get<double>(), p["K"].get<double>(),
                  p["N"].get<std::size_t>(), p["seed"].get<unsigned long long>(), p["strain"].get<double>(),
                  r.value("status", "?").c_str());
    csv += buf;
    for (const auto& o : obs) {
      for (const char* part : {"value", "stderr"}) {
        const bool have = grainflow::is_completed(r) && !r["result"]["observables"][o][part].is_null();
        csv += have ? "," + std::to_string(r["result"]["observables"][o][part].get<double>()) : ",";
      }
    }
    csv += "\n";
  }
  if (f.out.empty())
    std::cout << csv;
  else
    grainflow::write_file_atomically(f.out, csv, "--out");
  return 0;
}

struct FitFlags {
  std::string db, json;
  int bootstrap = 1000;
};

int fit_command(const FitFlags& f) {
  if (f.bootstrap < 0 || f.bootstrap > 1000000) throw grainflow::InputError("--bootstrap", "must be in [0, 1e6]");
  if (!f.json.empty()) grainflow::require_writable(f.json, "--json");
  const nlohmann::json db = grainflow::ResultsDatabase(f.db).read();
  const nlohmann::json fit = grainflow::fit_paper_laws(db, f.bootstrap);
  std::cout << grainflow::fit_table(fit);
  if (!f.json.empty()) grainflow::write_file_atomically(f.json, fit.dump(2) + "\n", "--json");
  return 0;
}

struct ReproduceFlags {
  std::string grid = "quick";
  int threads = std::max(1, omp_get_num_procs());
  std::string source_dir = GRAINFLOW_SOURCE_DIR;
};

// The paper's reproduction in one command: the sweep (resumable), the fit, a snapshot for
// Fig. 1a, and the figures, all under results/<grid>*.
int reproduce_command(const ReproduceFlags& f) {
  if (f.grid != "quick" && f.grid != "paper" && f.grid != "smoke")
    throw grainflow::InputError("--grid", "must be quick, paper or smoke (got " + f.grid + ")");
  const std::string base = "results/" + f.grid;
  std::filesystem::create_directories(base + "/figures");
  SweepFlags sf;
  sf.spec = f.source_dir + "/sweeps/" + f.grid + ".json";
  sf.db = base + ".json";
  sf.threads = f.threads;
  const int swept = sweep_command(sf);
  if (swept == 130) return swept;  // interrupted: nothing to fit yet
  // the fit: table on stdout and in results/<grid>/fit-table.txt, JSON beside the database
  const nlohmann::json fit = grainflow::fit_paper_laws(grainflow::ResultsDatabase(sf.db).read(), 1000);
  const std::string table = grainflow::fit_table(fit);
  std::cout << table;
  grainflow::write_file_atomically(base + "/fit-table.txt", table, "fit table");
  grainflow::write_file_atomically(base + "-fit.json", fit.dump(2) + "\n", "fit");
  // a snapshot of one state point for Fig. 1a (the paper's: I = 0.01, K = 1e-3), made once
  const grainflow::SweepSpec sweep = grainflow::load_sweep(sf.spec);
  const std::string snapshot = base + "/snapshot.xyz";
  if (!std::filesystem::exists(snapshot)) {
    grainflow::ShearRunSpec s;
    s.inertial_number = 0.01;
    s.softness = 1e-3;
    s.n = sweep.jobs.empty() ? 1000 : sweep.jobs.front().spec.n;
    s.strain = 2.0;
    s.threads = f.threads;
    s.snapshot = snapshot;
    std::fprintf(stderr, "grainflow reproduce: snapshot of I = 0.01, K = 1e-3 for Fig. 1a\n");
    grainflow::write_file_atomically(base + "/snapshot-run.json", grainflow::run_shear(s).dump(1), "snapshot");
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

int main(int argc, char** argv) {
  CLI::App app{"grainflow: 2D plane shear of frictional disks at prescribed normal stress (Lees-Edwards, DEM)"};
  app.set_version_flag("--version", std::string(grainflow::kVersion) + " (" + grainflow::kGitCommit + ")");
  app.require_subcommand(1);

  RunFlags run_flags;
  run_flags.spec.strain = 15.0;  // the paper samples 15 strain units
  run_flags.spec.threads = std::max(1, omp_get_num_procs());
  CLI::App* run = app.add_subcommand("run", "simulate one (I, K) state point and write its JSON record");
  add_state_point_flags(*run, run_flags);
  run->add_option("--strain", run_flags.spec.strain, "sheared strain units, in (0, 1e7]")->capture_default_str();
  run->add_option("--samples-per-strain", run_flags.spec.samples_per_strain,
                  "samples per strain unit (the paper: 20), in (0, 1e4]")
      ->capture_default_str();
  run->add_option("--out", run_flags.out, "output JSON path")->capture_default_str();
  run->add_option("--checkpoint", run_flags.spec.checkpoint,
                  "save the full state here every --checkpoint-interval; if it exists, resume from it");
  run->add_option("--checkpoint-interval", run_flags.spec.checkpoint_interval_s, "wall seconds between checkpoints")
      ->capture_default_str();
  run->add_option("--snapshot", run_flags.spec.snapshot,
                  "write the final state as extended XYZ for OVITO (grains; contacts in FILE.contacts.xyz)");
  run->add_option("--target-error", run_flags.spec.target_error,
                  "stop once F, dv_over_gd, A and Psi_gd have relative errors below this, in (0, 1]; "
                  "0: run exactly --strain")
      ->capture_default_str();
  run->add_option("--min-strain", run_flags.spec.min_strain, "with --target-error: strain run at least")
      ->capture_default_str();
  run->add_option("--max-strain", run_flags.spec.max_strain, "with --target-error: strain run at most")
      ->capture_default_str();
  run->add_option("--replicas", run_flags.spec.replicas,
                  "independent seeds seed, seed+1, ... averaged; their scatter is the error, in [1, 1000]")
      ->capture_default_str();
  // the flow's homogeneity and its diagnostics (docs/model.md "Homogeneity")
  run->add_option("--profile-bins", run_flags.spec.profile_bins,
                  "bins of y/Ly for the velocity profile (the layer stresses use 10), in [2, 1000]")
      ->capture_default_str();
  run->add_option("--aspect", run_flags.spec.aspect, "cell aspect ratio Lx/Ly, in [0.1, 10]")->capture_default_str();
  run->add_flag("--start-from-rest", run_flags.spec.start_from_rest,
                "start the shear with the grains at rest instead of the affine profile (a diagnostic)");
  run->add_flag("--positions-only-rescale", run_flags.spec.positions_only_rescale,
                "the height control's old scheme: y rescaled, v_x not (slip at y = 0; a diagnostic)");

  RunFlags bench_flags;
  BenchFlags bench_opts;
  CLI::App* bench = app.add_subcommand("bench", "particle-steps per second in a sheared steady state");
  add_state_point_flags(*bench, bench_flags);
  bench->add_option("--steps", bench_opts.steps, "timed steps per repeat, >= 1")->capture_default_str();
  bench->add_option("--repeats", bench_opts.repeats, "timed repeats (the median is reported), in [1, 1000]")
      ->capture_default_str();
  bench->add_option("--warm-strain", bench_opts.warm_strain, "strain sheared before timing, >= 0")
      ->capture_default_str();
  bench->add_flag("--json", bench_opts.json, "print the result as JSON");

  SweepFlags sweep_flags;
  CLI::App* sweep =
      app.add_subcommand("sweep", "run every (I, K) job of a sweep specification into its results database");
  sweep->add_option("SPEC", sweep_flags.spec, "sweep specification (JSON), e.g. sweeps/quick.json")->required();
  sweep
      ->add_option("--threads", sweep_flags.threads,
                   "thread budget shared by the concurrent jobs, in [1, 1024] (with --slurm: per array task, "
                   "default 1)")
      ->capture_default_str();
  sweep->add_option("--db", sweep_flags.db, "results database (default: results/<sweep name>.json)");
  sweep->add_flag("--dry-run", sweep_flags.dry_run, "list the jobs still to run and their predicted cost");
  sweep
      ->add_option("--checkpoint-interval", sweep_flags.checkpoint_interval,
                   "wall seconds between checkpoints of each running job (in <db>.checkpoints/)")
      ->capture_default_str();
  sweep->add_option("--shard", sweep_flags.shard,
                    "k/n: run only shard k of n (k in [1, n], n in [1, jobs]; the same partition for every k, "
                    "balanced by predicted cost) into <db>.shard-k-of-n.json beside --db, skipping jobs "
                    "completed in either; fold the shards in with `db merge`");
  SlurmFlags& sl = sweep_flags.slurm;
  sweep->add_flag("--slurm", sl.on,
                  "write and submit a Slurm job array (task k runs --shard k/n, --threads per task, default 1) "
                  "and a merge job after it; submits only the shards with work left; with --dry-run only writes "
                  "the scripts");
  sweep->add_option("--slurm-tasks", sl.tasks, "with --slurm: array tasks n, in [1, jobs] (default: one per job)");
  sweep
      ->add_option("--slurm-rate", sl.timing.rate,
                   "with --slurm: particle-steps per second per thread assumed for the time limits")
      ->capture_default_str();
  sweep
      ->add_option("--slurm-margin", sl.timing.margin,
                   "with --slurm: time limit = margin x predicted + 5 min, margin in [1, 100]")
      ->capture_default_str();
  sweep
      ->add_option("--slurm-requeues", sl.requeues,
                   "with --slurm: times a task that reaches its time limit requeues itself, in [0, 100]")
      ->capture_default_str();
  sweep->add_option("--slurm-dir", sl.dir, "with --slurm: scripts and logs (default: <db without .json>.slurm)");
  sweep->add_option("--slurm-arg", sl.sbatch_args,
                    "with --slurm: an sbatch option for both jobs, e.g. --slurm-arg=--partition=short (repeatable)");

  DbFlags db_flags;
  CLI::App* db = app.add_subcommand("db", "inspect and combine results databases");
  db->require_subcommand(1);
  CLI::App* db_list_cmd = db->add_subcommand("list", "one line per record");
  db_list_cmd->add_option("DB", db_flags.db, "database")->required();
  CLI::App* db_show_cmd = db->add_subcommand("show", "print one record");
  db_show_cmd->add_option("DB", db_flags.db, "database")->required();
  db_show_cmd->add_option("KEY", db_flags.key, "index from `db list`, or the record's key")->required();
  CLI::App* db_merge_cmd = db->add_subcommand("merge", "fold databases into DEST (no duplicates)");
  db_merge_cmd->add_option("DEST", db_flags.db, "destination database (created if missing)")->required();
  db_merge_cmd->add_option("SOURCES", db_flags.sources, "databases to fold in")->required();
  db_merge_cmd->add_option("--spec", db_flags.spec,
                           "then list the jobs of this sweep that DEST lacks or holds failed; exit 1 if any");
  CLI::App* db_csv_cmd = db->add_subcommand("export-csv", "observables of every record as CSV");
  db_csv_cmd->add_option("DB", db_flags.db, "database")->required();
  db_csv_cmd->add_option("--out", db_flags.out, "CSV path (default: standard output)");

  FitFlags fit_flags;
  CLI::App* fit = app.add_subcommand("fit", "fit the paper's scaling laws to a results database");
  fit->add_option("--db", fit_flags.db, "results database, e.g. results/quick.json")->required();
  fit->add_option("--json", fit_flags.json, "also write the fit as JSON");
  fit->add_option("--bootstrap", fit_flags.bootstrap, "bootstrap resamples over records (0: none), in [0, 1e6]")
      ->capture_default_str();

  ReproduceFlags repro_flags;
  CLI::App* repro = app.add_subcommand("reproduce", "the paper's reproduction: sweep, fit, snapshot and figures");
  repro->add_option("--grid", repro_flags.grid, "quick (about 20 min on 2 cores), paper (days), or smoke")
      ->capture_default_str();
  repro->add_option("--threads", repro_flags.threads, "thread budget, in [1, 1024]")->capture_default_str();
  repro->add_option("--source-dir", repro_flags.source_dir, "where sweeps/ and tools/ are")->capture_default_str();

  grainflow::install_stop_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "grainflow: error: %s\n", e.what());
    return kBadInput;
  }
  try {
    if (*run) return run_command(run_flags);
    sweep_flags.threads_given = sweep->count("--threads") > 0;
    if (*sweep) return sweep_command(sweep_flags);
    if (*fit) return fit_command(fit_flags);
    if (*repro) return reproduce_command(repro_flags);
    if (*db_list_cmd) return db_list(db_flags);
    if (*db_show_cmd) return db_show(db_flags);
    if (*db_merge_cmd) return db_merge(db_flags);
    if (*db_csv_cmd) return db_export_csv(db_flags);
    if (*bench) return bench_command(bench_flags, bench_opts);
  } catch (const grainflow::InputError& e) {
    std::fprintf(stderr, "grainflow: error: %s\n", e.what());
    return kBadInput;
  } catch (const grainflow::RunInterrupted& e) {
    std::fprintf(stderr, "grainflow: interrupted: %s; run the same command again (with --checkpoint) to resume\n",
                 e.what());
    return 130;
  } catch (const grainflow::SimulationError& e) {
    std::fprintf(stderr, "grainflow: simulation failed: %s\n", e.what());
    return 3;
  }
  return 0;
}
