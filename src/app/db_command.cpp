// `grainflow db list|show|merge|export-csv|compare|migrate`: inspect and combine results databases.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/fit/compare.hpp"
#include "grainflow/run/cell_ringing.hpp"
#include "grainflow/run/finite_size.hpp"
#include "grainflow/sim/state_io.hpp"
#include "grainflow/sweep/results_database.hpp"
#include "grainflow/sweep/sweep_spec.hpp"

namespace grainflow::cli {

namespace {

struct DbFlags {
  std::string db, key, out, spec;
  std::vector<std::string> sources;
  std::string other;  // compare: B
  CompareOptions compare;
  bool full = false;  // show: with the heavy parts
};

void merge_into(ResultsDatabase& dest, const std::string& src) {
  const std::size_t taken = dest.merge_from(src);
  std::fprintf(stderr, "grainflow db: merged %zu records of %s into %s\n", taken, src.c_str(), dest.path().c_str());
}

// one line per record: status, state point, seed, and the paper's observables
int db_list(const DbFlags& f) {
  const nlohmann::json db = read_existing_database(f.db, "DB");
  std::size_t k = 0;
  for (auto it = db["records"].begin(); it != db["records"].end(); ++it, ++k) {
    const auto& r = it.value();
    const auto& p = r["parameters"];
    std::printf("%3zu %-9s I=%-7g K=%-7g N=%-6zu seed=%-3llu", k, r.value("status", "?").c_str(), p["I"].get<double>(),
                p["K"].get<double>(), p["N"].get<std::size_t>(), p["seed"].get<unsigned long long>());
    if (is_completed(r))
      for (const char* o : {"F", "dv_over_gd", "A", "Psi_gd", "mu_eff"}) {
        const auto& e = r["result"]["observables"][o];
        if (e["value"].is_null())
          std::printf(" %s=n/a", o);
        else
          std::printf(" %s=%.4g", o, e["value"].get<double>());
      }
    if (is_completed(r))  // docs/model.md section 16
      std::printf(" cell=%s", finite_size_label(r["result"]).c_str());
    if (!is_completed(r)) std::printf(" error: %s", r.value("error", "").c_str());
    std::printf("\n");
  }
  return 0;
}

// one record by key (a probe of its folder), or by its index in `db list`
int db_show(const DbFlags& f) {
  const RecordParts parts = f.full ? RecordParts::full : RecordParts::summary;
  const bool index = !f.key.empty() && f.key.find_first_not_of("0123456789") == std::string::npos;
  nlohmann::json record = index ? nlohmann::json(nullptr) : read_existing_record(f.db, "DB", f.key, parts);
  if (index) {
    const nlohmann::json db = read_existing_database(f.db, "DB");
    const std::size_t k = std::stoull(f.key);
    if (k < db["records"].size())
      record = read_existing_record(f.db, "DB", std::next(db["records"].begin(), static_cast<long>(k)).key(), parts);
  }
  if (record.is_null())
    throw InputError("KEY", "no record " + f.key + " in " + f.db + " (give an index from `db list` or a key)");
  std::cout << record.dump(2) << "\n";
  return 0;
}

// fold the sources into DEST; with --spec, then list the sweep's jobs DEST does not hold completed
int db_merge(const DbFlags& f) {
  const SweepSpec sweep = f.spec.empty() ? SweepSpec{} : load_sweep(f.spec);
  // every source must be a database (a missing one is a typo, not an empty database), and
  // all are checked before DEST is touched
  for (const std::string& src : f.sources) read_existing_record(src, "SOURCES", "", RecordParts::summary);
  // DEST may start from nothing, and says so first
  if (!std::filesystem::exists(f.db))
    std::fprintf(stderr, "grainflow db: %s does not exist yet: starting it from nothing\n", f.db.c_str());
  else
    read_existing_record(f.db, "DEST", "", RecordParts::summary);  // an existing DEST must be a database too
  ResultsDatabase dest(f.db);
  for (const std::string& src : f.sources) merge_into(dest, src);
  if (f.spec.empty()) return 0;
  std::size_t left = 0;
  for (const SweepJob& j : sweep.jobs) {
    const nlohmann::json r = dest.find(j.key);
    if (is_completed(r)) continue;
    ++left;
    std::fprintf(stderr, "grainflow db: not completed: I=%g K=%g N=%zu seed=%llu: %s\n", j.spec.inertial_number,
                 j.spec.softness, j.spec.n, static_cast<unsigned long long>(j.spec.seed),
                 r.is_null() ? "no record" : ("failed: " + r.value("error", "")).c_str());
  }
  std::fprintf(stderr, "grainflow db: %s holds %zu of the %zu jobs of %s completed\n", f.db.c_str(),
               sweep.jobs.size() - left, sweep.jobs.size(), f.spec.c_str());
  return left > 0 ? 1 : 0;
}

int db_export_csv(const DbFlags& f) {
  // --full: every record read whole, so that a record older than its cell_ringing block gets it from its psi curve
  const nlohmann::json db = read_existing_database(f.db, "DB", f.full ? RecordParts::full : RecordParts::summary);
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
                                        "sliding_fraction",
                                        "F_once",
                                        "F_magnitude",
                                        "F_normal",
                                        "dv_local_over_gd"};
  std::string csv = "I,K,N,seed,strain,status";
  for (const auto& o : obs) csv += "," + o + "," + o + "_stderr";
  const std::vector<std::string> ringing = {"period",           "period_stderr",           "weight",   "weight_stderr",
                                            "weight_all_peaks", "weight_all_peaks_stderr", "lifetime", "lifetime_stderr",
                                            "quality",          "affine_shear_period"};
  for (const auto& c : ringing) csv += ",ringing_" + c;
  csv += ",ringing_significant,ringing_window_short";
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
        const bool have = is_completed(r) && !r["result"]["observables"][o][part].is_null();
        csv += have ? "," + std::to_string(r["result"]["observables"][o][part].get<double>()) : ",";
      }
    }
    // the cell's ringing (run/cell_ringing.hpp): empty where psi has no peak or the record lacks the block
    const nlohmann::json ring = is_completed(r) ? record_cell_ringing(r["result"]) : nlohmann::json::object();
    for (const auto& c : ringing) {
      const bool have = ring.value("found", false) && ring.contains(c) && ring[c].is_number();
      csv += have ? "," + std::to_string(ring[c].get<double>()) : ",";
    }
    for (const char* flag : {"significant", "window_short"}) {  // 1 or 0; empty where not known
      const bool have = ring.value("found", false) && ring.contains(flag) && ring[flag].is_boolean();
      csv += have ? (ring[flag].get<bool>() ? ",1" : ",0") : ",";
    }
    csv += "\n";
  }
  if (f.out.empty())
    std::cout << csv;
  else
    write_file_atomically(f.out, csv, "--out");
  return 0;
}

// A against B, point by point and law by law; exit 0 if they agree within errors, 1 if not
int db_compare(const DbFlags& f) {
  if (!(f.compare.z_limit > 0.0)) throw InputError("--z", "must be > 0");
  if (!(f.compare.rms_limit >= 0.0)) throw InputError("--rms", "must be >= 0 (0: the bound of --rms-false-alarm)");
  if (!(f.compare.rms_false_alarm > 0.0 && f.compare.rms_false_alarm < 1.0))
    throw InputError("--rms-false-alarm", "must be in (0, 1)");
  const nlohmann::json a = read_existing_database(f.db, "A", RecordParts::fit),
                       b = read_existing_database(f.other, "B", RecordParts::fit);
  if (!f.out.empty()) require_writable(f.out, "--json");
  const nlohmann::json c = compare_databases(a, b, f.compare);
  std::cout << compare_report(c, f.db, f.other);
  if (!f.out.empty()) write_file_atomically(f.out, c.dump(2) + "\n", "--json");
  return c["agree"].get<bool>() ? 0 : 1;
}

// a grainflow.db/1 file converted to the grainflow.db/2 layout at a new path; OLD is left as it was
int db_migrate(const DbFlags& f) {
  const nlohmann::json old = read_existing_database(f.other, "OLD", RecordParts::summary);
  if (old["schema"] != kLegacyDatabaseSchema)
    throw InputError("OLD", f.other + " is already a " + std::string(kDatabaseSchema) + " database");
  if (std::filesystem::exists(f.db))
    throw InputError("NEW", f.db + " exists; give a new path (or fold into it with `grainflow db merge`)");
  ResultsDatabase dest(f.db);
  merge_into(dest, f.other);
  return 0;
}

}  // namespace

std::vector<Command> add_db_commands(CLI::App& app) {
  auto f = std::make_shared<DbFlags>();
  CLI::App* db = app.add_subcommand("db", "inspect and combine results databases");
  db->require_subcommand(1);
  CLI::App* list = db->add_subcommand("list", "one line per record");
  list->add_option("DB", f->db, "database")->required();
  CLI::App* show = db->add_subcommand("show", "print one record");
  show->add_option("DB", f->db, "database")->required();
  show->add_option("KEY", f->key, "index from `db list`, or the record's key")->required();
  show->add_flag("--full", f->full, "with the heavy parts: series, psi(t), PDFs, profiles, layers");
  CLI::App* merge = db->add_subcommand("merge", "fold databases into DEST (no duplicates)");
  merge->add_option("DEST", f->db, "destination database (created if missing)")->required();
  merge->add_option("SOURCES", f->sources, "databases to fold in")->required();
  merge->add_option("--spec", f->spec,
                    "then list the jobs of this sweep that DEST lacks or holds failed; exit 1 if any");
  CLI::App* csv = db->add_subcommand("export-csv", "observables of every record as CSV");
  csv->add_option("DB", f->db, "database")->required();
  csv->add_option("--out", f->out, "CSV path (default: standard output)");
  csv->add_flag("--full", f->full,
                "read every record whole: a record written before its cell_ringing block (2026-12-24) gets the "
                "ringing columns from its psi curve");
  CLI::App* compare = db->add_subcommand(
      "compare", "two databases of one grid: z per state point and observable, the fitted laws' intervals, a verdict");
  compare->add_option("A", f->db, "database, e.g. the committed reference results/reference/quick.json")->required();
  compare->add_option("B", f->other, "database, e.g. your own results/quick.gfdb")->required();
  compare->add_option("--z", f->compare.z_limit, "a point's observable differs beyond this |z|")->capture_default_str();
  compare->add_option("--rms", f->compare.rms_limit,
                      "an observable differs when its rms z exceeds this fixed bound, >= 0 (0: the bound of "
                      "--rms-false-alarm for its number of points)")
      ->capture_default_str();
  compare->add_option("--rms-false-alarm", f->compare.rms_false_alarm,
                      "an observable differs when its rms z over n points exceeds 1.25 (errors right to 25%) times "
                      "what n right z's exceed with this probability, in (0, 1)")
      ->capture_default_str();
  compare->add_option("--json", f->out, "also write the comparison as JSON");
  CLI::App* migrate =
      db->add_subcommand("migrate", "convert a grainflow.db/1 file (read-only) into the grainflow.db/2 layout");
  migrate->add_option("OLD", f->other, "the grainflow.db/1 file, e.g. results/old.json")->required();
  migrate->add_option("NEW", f->db, "the new database, e.g. results/paper.gfdb (must not exist)")->required();
  return {{list, [f] { return db_list(*f); }},       {migrate, [f] { return db_migrate(*f); }},
          {compare, [f] { return db_compare(*f); }}, {show, [f] { return db_show(*f); }},
          {merge, [f] { return db_merge(*f); }},     {csv, [f] { return db_export_csv(*f); }}};
}

}  // namespace grainflow::cli
