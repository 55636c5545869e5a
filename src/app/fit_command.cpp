// `grainflow fit`: the paper's laws fitted to a results database, as a table and as JSON.
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/fit/paper_laws.hpp"
#include "grainflow/sim/state_io.hpp"
#include "grainflow/sweep/results_database.hpp"

namespace grainflow::cli {

namespace {

struct FitFlags {
  std::string db, json;
  int bootstrap = 1000;
  bool keep_small_cells = false;
};

int fit_command(const FitFlags& f) {
  if (f.bootstrap < 0 || f.bootstrap > 1000000) throw InputError("--bootstrap", "must be in [0, 1e6]");
  const nlohmann::json db = read_existing_database(f.db, "--db", RecordParts::fit);  // before --json is probed
  if (!f.json.empty()) require_writable(f.json, "--json");
  const nlohmann::json fit = fit_paper_laws(db, f.bootstrap, 1, !f.keep_small_cells);
  std::cout << fit_table(fit);
  if (!f.json.empty()) write_file_atomically(f.json, fit.dump(2) + "\n", "--json");
  return 0;
}

}  // namespace

Command add_fit_command(CLI::App& app) {
  auto f = std::make_shared<FitFlags>();
  CLI::App* fit = app.add_subcommand("fit", "fit the paper's scaling laws to a results database");
  fit->add_option("--db", f->db, "results database, e.g. results/quick.gfdb")->required();
  fit->add_option("--json", f->json, "also write the fit as JSON");
  fit->add_option("--bootstrap", f->bootstrap, "bootstrap resamples over records (0: none), in [0, 1e6]")
      ->capture_default_str();
  fit->add_flag("--keep-small-cells", f->keep_small_cells,
                "fit the records whose finite-size verdict is too_small too (left out by default: docs/model.md "
                "section 16)");
  return {fit, [f] { return fit_command(*f); }};
}

}  // namespace grainflow::cli
