// `grainflow run`: one (I, K) state point to its JSON record.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "cli.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/sim/state_io.hpp"
#include "grainflow/sweep/run_watch.hpp"

namespace grainflow::cli {

namespace {

struct RunCommandFlags {
  RunFlags run;
  double progress_interval_s = 30.0;
};

// Messages on stderr: whole lines, and on a terminal one live progress line redrawn in place
// (cleared before the next whole line).
class Reporter {
 public:
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  void line(const std::string& s) {
    std::lock_guard<std::mutex> g(m_);
    std::fprintf(stderr, "%sgrainflow: %s\n", live_ ? "\r\033[K" : "", s.c_str());
    live_ = false;
  }
  void live(const std::string& s) {
    std::lock_guard<std::mutex> g(m_);
    std::fprintf(stderr, "\r\033[Kgrainflow: %s", s.c_str());
    std::fflush(stderr);
    live_ = true;
  }
  ~Reporter() {
    if (live_) std::fprintf(stderr, "\n");
  }

 private:
  std::mutex m_;
  bool live_ = false;
};

// A thread that watches a run's counters: the wall time predicted from the rate of its first
// steps, then a progress line with the ETA every `interval_s` (every second, in place, on a
// terminal). Stopped and joined when it goes out of scope.
class ProgressThread {
 public:
  ProgressThread(const ShearRunSpec& spec, const RunCounters& counters, Reporter& out, double interval_s)
      : watch_(spec, counters), out_(out) {
    out_.line(watch_.prediction());
    thread_ = std::thread([this, interval_s] {
      using Clock = RunWatch::Clock;
      const double every = out_.tty ? 1.0 : interval_s;
      const auto start = Clock::now();
      auto last = start;
      bool predicted = false;
      std::unique_lock<std::mutex> lock(m_);
      while (!stop_) {
        cv_.wait_for(lock, std::chrono::milliseconds(100));
        const auto now = Clock::now();
        if (auto m = watch_.first_rate(now)) {
          out_.line(*m);
          predicted = true;
        }
        if (auto m = watch_.phase_rate(now)) out_.line(*m);
        // progress lines follow the prediction (or, if no step has run yet, come anyway after 10 s)
        if ((predicted || std::chrono::duration<double>(now - start).count() >= 10.0) &&
            std::chrono::duration<double>(now - last).count() >= every) {
          last = now;
          const std::string p = watch_.progress_line(now);
          out_.tty ? out_.live(p) : out_.line(p);
        }
      }
    });
  }
  ~ProgressThread() {
    {
      std::lock_guard<std::mutex> g(m_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  ProgressThread(const ProgressThread&) = delete;
  ProgressThread& operator=(const ProgressThread&) = delete;

 private:
  RunWatch watch_;
  Reporter& out_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

int run_command(RunCommandFlags& rf) {
  RunFlags& f = rf.run;
  finish_spec(f);
  if (!(rf.progress_interval_s >= 0.1 && rf.progress_interval_s <= 3600.0))
    throw InputError("--progress-interval", "must be in [0.1, 3600] seconds");
  require_writable(f.out, "--out");  // refuse before any work, leave nothing behind
  if (!f.spec.snapshot.empty()) require_writable(f.spec.snapshot, "--snapshot");
  if (f.spec.failure_state.empty()) f.spec.failure_state = f.out + ".failed-state.json";  // if it blows up
  nlohmann::json result;
  if (f.quiet) {
    result = run_replicas(f.spec);
  } else {
    Reporter out;
    RunCounters counters;
    f.spec.counters = &counters;
    ProgressThread watch(f.spec, counters, out, rf.progress_interval_s);
    result = run_replicas(f.spec, [&out](const std::string& m) { out.line(m); });
  }
  write_file_atomically(f.out, result.dump(2) + "\n", "--out");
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
  if (const std::string w = result_warning(result); !w.empty())
    std::fprintf(stderr, "grainflow: warning: %s\n", w.c_str());
  return 0;
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto rf = std::make_shared<RunCommandFlags>();
  RunFlags* f = &rf->run;
  f->spec.strain = 15.0;  // the paper samples 15 strain units
  f->spec.threads = std::max(1, omp_get_num_procs());
  CLI::App* run = app.add_subcommand("run", "simulate one (I, K) state point and write its JSON record");
  add_state_point_flags(*run, *f);
  ShearRunSpec& s = f->spec;
  run->add_option("--strain", s.strain, "sheared strain units, in (0, 1e7]")->capture_default_str();
  run->add_option("--samples-per-strain", s.samples_per_strain, "samples per strain unit (the paper: 20), in (0, 1e4]")
      ->capture_default_str();
  run->add_option("--out", f->out, "output JSON path")->capture_default_str();
  run->add_option("--checkpoint", s.checkpoint,
                  "save the full state here every --checkpoint-interval; if it exists, resume from it");
  run->add_option("--checkpoint-interval", s.checkpoint_interval_s, "wall seconds between checkpoints")
      ->capture_default_str();
  run->add_option("--snapshot", s.snapshot,
                  "write the final state as extended XYZ for OVITO (grains; contacts in FILE.contacts.xyz)");
  run->add_option("--target-error", s.target_error,
                  "stop once F, dv_over_gd, A and Psi_gd have reliable relative errors below this, in (0, 1]; "
                  "0: run exactly --strain")
      ->capture_default_str();
  run->add_option("--target-error-psi", s.target_error_psi,
                  "with --target-error: the target for Psi_gd instead, in (0, 1]; 0: --target-error")
      ->capture_default_str();
  run->add_option("--min-strain", s.min_strain, "with --target-error: strain run at least")->capture_default_str();
  run->add_option("--max-strain", s.max_strain, "with --target-error: strain run at most")->capture_default_str();
  run->add_option("--replicas", s.replicas,
                  "independent seeds seed, seed+1, ... averaged; their scatter is the error, in [1, 1000]")
      ->capture_default_str();
  // the flow's homogeneity and its diagnostics (docs/model.md "Homogeneity")
  run->add_option("--profile-bins", s.profile_bins,
                  "bins of y/Ly for the velocity profile (the layer stresses use 10), in [2, 1000]")
      ->capture_default_str();
  run->add_option("--aspect", s.aspect, "cell aspect ratio Lx/Ly, in [0.1, 10]")->capture_default_str();
  run->add_flag("--start-from-rest", s.start_from_rest,
                "start the shear with the grains at rest instead of the affine profile (a diagnostic)");
  run->add_flag("--positions-only-rescale", s.positions_only_rescale,
                "the height control's old scheme: y rescaled, v_x not (slip at y = 0; a diagnostic)");
  run->add_option("--progress-interval", rf->progress_interval_s,
                  "seconds between progress lines (with the ETA) when stderr is not a terminal, in [0.1, 3600]")
      ->capture_default_str();
  return {run, [rf] { return run_command(*rf); }};
}

}  // namespace grainflow::cli
