// `grainflow run`: one (I, K) state point to its JSON record.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "cli.hpp"
#include "grainflow/sim/state_io.hpp"

namespace grainflow::cli {

namespace {

int run_command(RunFlags& f) {
  finish_spec(f);
  require_writable(f.out, "--out");  // refuse before any work, leave nothing behind
  if (!f.spec.snapshot.empty()) require_writable(f.spec.snapshot, "--snapshot");
  if (f.spec.failure_state.empty()) f.spec.failure_state = f.out + ".failed-state.json";  // if it blows up
  const nlohmann::json result = run_replicas(f.spec, progress_for(f));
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
      else
        std::snprintf(buf, sizeof buf, " %s = %.4g +- %.2g", k, e["value"].get<double>(), e["stderr"].get<double>());
      line += buf;
    }
    std::fprintf(stderr, "grainflow: wrote %s:%s; %.3g particle-steps/s\n", f.out.c_str(), line.c_str(),
                 result["particle_steps_per_s"].get<double>());
  }
  return 0;
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto f = std::make_shared<RunFlags>();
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
                  "stop once F, dv_over_gd, A and Psi_gd have relative errors below this, in (0, 1]; "
                  "0: run exactly --strain")
      ->capture_default_str();
  run->add_option("--min-strain", s.min_strain, "with --target-error: strain run at least")->capture_default_str();
  run->add_option("--max-strain", s.max_strain, "with --target-error: strain run at most")->capture_default_str();
  run->add_option("--replicas", s.replicas,
                  "independent seeds seed, seed+1, ... averaged; their scatter is the error, in [1, 1000]")
      ->capture_default_str();
  return {run, [f] { return run_command(*f); }};
}

}  // namespace grainflow::cli
