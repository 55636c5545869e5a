#include "grainflow/sweep/sweep_spec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <tuple>

#include "grainflow/contact/contact_law.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/sim/state_io.hpp"

namespace grainflow {

namespace {

const std::set<std::string> kTopKeys = {"name", "comment", "grid", "points", "run"};
const std::set<std::string> kRunKeys = {"N",
                                        "strain",
                                        "seeds",
                                        "samples_per_strain",
                                        "nc",
                                        "skin",
                                        "restitution",
                                        "friction",
                                        "kt_over_kn",
                                        "pressure_response_strain",
                                        "pressure_response_max_time",
                                        "target_error",
                                        "target_error_psi",
                                        "min_strain",
                                        "max_strain",
                                        "polydispersity",
                                        "size_sampling",
                                        "grain_body",
                                        "size_law",
                                        "damping",
                                        "dashpot",
                                        "tangential_damping",
                                        "rolling_friction",
                                        "preparation",
                                        "tiles",
                                        "max_overlap",
                                        "comment"};

void refuse_unknown(const nlohmann::json& obj, const std::set<std::string>& allowed, const std::string& where,
                    const std::string& source) {
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!allowed.count(it.key())) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw InputError(where + it.key(), "unknown key in " + source + " (allowed: " + list + ")");
    }
}

double number(const nlohmann::json& j, const std::string& field, const std::string& source) {
  if (!j.is_number()) throw InputError(field, "must be a number in " + source + " (got " + j.dump() + ")");
  return j.get<double>();
}

std::vector<double> numbers(const nlohmann::json& j, const std::string& field, const std::string& source) {
  if (!j.is_array() || j.empty()) throw InputError(field, "must be a non-empty list of numbers in " + source);
  std::vector<double> out;
  for (std::size_t k = 0; k < j.size(); ++k) out.push_back(number(j[k], field + "[" + std::to_string(k) + "]", source));
  return out;
}

// Read a "run" object (the sweep's, or a point's own, `prefix` naming it in messages) over
// `base` and `seeds`: what it names replaces their value, the rest is kept.
void read_run(const nlohmann::json& run, const std::string& prefix, const std::string& source, ShearRunSpec& base,
              std::vector<std::uint64_t>& seeds) {
  if (!run.is_object()) throw InputError(prefix.substr(0, prefix.size() - 1), "must be an object (" + source + ")");
  refuse_unknown(run, kRunKeys, prefix, source);
  auto get = [&](const char* key, double& into) {
    if (run.contains(key)) into = number(run[key], prefix + key, source);
  };
  double n = static_cast<double>(base.n);
  get("N", n);
  get("strain", base.strain);
  get("samples_per_strain", base.samples_per_strain);
  get("nc", base.steps_per_collision);
  get("skin", base.skin);
  get("restitution", base.restitution);
  get("friction", base.friction);
  get("kt_over_kn", base.kt_over_kn);
  get("tangential_damping", base.tangential_damping);
  get("rolling_friction", base.rolling_friction);
  get("polydispersity", base.polydispersity);
  get("max_overlap", base.max_overlap);
  if (run.contains("size_sampling")) {
    if (!run["size_sampling"].is_string())
      throw InputError(prefix + "size_sampling", "must be \"quantiles\" or \"independent\" in " + source);
    base.size_sampling = size_sampling_from_string(run["size_sampling"].get<std::string>(), prefix + "size_sampling");
  }
  if (run.contains("grain_body")) {
    if (!run["grain_body"].is_string())
      throw InputError(prefix + "grain_body", "must be \"disk\" or \"sphere\" in " + source);
    base.grain_body = grain_body_from_string(run["grain_body"].get<std::string>(), prefix + "grain_body");
  }
  if (run.contains("size_law")) {
    if (!run["size_law"].is_string())
      throw InputError(prefix + "size_law", "must be \"diameter\" or \"area\" in " + source);
    base.size_law = size_law_from_string(run["size_law"].get<std::string>(), prefix + "size_law");
  }
  if (run.contains("preparation")) {
    if (!run["preparation"].is_string())
      throw InputError(prefix + "preparation", "must be \"compression\" or \"fire\" in " + source);
    base.preparation = preparation_method_from_string(run["preparation"].get<std::string>(), prefix + "preparation");
  }
  if (run.contains("tiles")) {
    const double t = number(run["tiles"], prefix + "tiles", source);
    if (!(t >= 1 && t <= 1000 && t == std::floor(t)))
      throw InputError(prefix + "tiles",
                       "must be a whole number in [1, 1000] in " + source + " (got " + run["tiles"].dump() + ")");
    base.tiles = static_cast<int>(t);
  }
  if (run.contains("damping")) {
    const nlohmann::json& v = run["damping"];
    if (!v.is_string() || (v != "per-pair" && v != "single"))
      throw InputError(prefix + "damping", "must be \"per-pair\" or \"single\" in " + source);
    base.single_damping = v == "single";
  }
  if (run.contains("dashpot")) {
    const nlohmann::json& v = run["dashpot"];
    if (!v.is_string() || (v != "clipped" && v != "unclipped"))
      throw InputError(prefix + "dashpot", "must be \"clipped\" or \"unclipped\" in " + source);
    base.unclipped_dashpot = v == "unclipped";
  }
  get("pressure_response_strain", base.response_strain);
  get("pressure_response_max_time", base.response_time_max);
  get("target_error", base.target_error);
  get("target_error_psi", base.target_error_psi);
  get("min_strain", base.min_strain);
  get("max_strain", base.max_strain);
  if (!(n >= 2 && n <= 1e7 && n == std::floor(n))) throw InputError(prefix + "N", "must be a whole number in [2, 1e7]");
  base.n = static_cast<std::size_t>(n);
  if (run.contains("seeds")) {
    seeds.clear();
    for (double s : numbers(run["seeds"], prefix + "seeds", source)) {
      if (!(s >= 0 && s == std::floor(s) && s < 9e15))
        throw InputError(prefix + "seeds", "seeds are whole numbers >= 0");
      seeds.push_back(static_cast<std::uint64_t>(s));
    }
  }
}

}  // namespace

nlohmann::json job_parameters(const ShearRunSpec& s) { return run_parameters(s); }

double predicted_preparation_steps(const ShearRunSpec& s) {
  if (!s.prepared_in.empty()) return 0.0;  // a saved packing is loaded, not made
  if (s.tiles > 1) {  // the tile's preparation: the copies cost one pass over N (sim/tiled_packing.hpp)
    ShearRunSpec tile = s;
    tile.n = s.preparation_grains();
    tile.tiles = 1;
    return predicted_preparation_steps(tile);
  }
  if (s.preparation == PreparationMethod::Fire) {
    // FIRE's time grows as log N and falls with K (docs/performance.md "Large cells", seed 1):
    // 13, 17, 22 and 32 t_i at N = 10^3 to 10^6 (K = 1e-3); 11, 17, 27 and 51 t_i at
    // K = 1e-2 to 1e-5 (N = 10^4). At its own step t_c / min(n_c, 20).
    const double dt = smallest_pair_collision_time(s) / std::min(s.steps_per_collision, kFireStepsPerCollision);
    const double decades = std::log10(static_cast<double>(s.n) / 1e4);
    return std::max(8.0, 17.0 * (1.0 + 0.3 * decades) * std::pow(s.softness / 1e-3, -0.2)) / dt;
  }
  const double dt = smallest_pair_collision_time(s) / s.steps_per_collision;
  // the compression's time grows with N (docs/performance.md, measured at K = 1e-3, n_c = 50):
  // 18 t_i at N = 10^3, 32 at 10^4, 92 at 10^5; linear in log10 N between those, the last
  // slope beyond (it ends when the grains are at rest at P)
  const double x = std::log10(static_cast<double>(s.n) / 1000.0);
  const double t_compress = std::max(15.0, x <= 1.0 ? 18.0 + 14.0 * x : 32.0 + 60.0 * (x - 1.0));
  return t_compress / dt;
}

double predicted_shear_steps(const ShearRunSpec& s) {
  const double dt = smallest_pair_collision_time(s) / s.steps_per_collision;
  const double strain = s.target_error > 0.0 ? s.max_strain : s.strain;
  return strain / (s.inertial_number * dt);
}

double predicted_particle_steps(const ShearRunSpec& s) {
  return particle_steps(static_cast<double>(s.n), static_cast<double>(s.preparation_grains()),
                        predicted_preparation_steps(s), predicted_shear_steps(s));
}

SweepSpec parse_sweep(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw InputError("sweep", source + " must hold a JSON object");
  refuse_unknown(j, kTopKeys, "", source);
  SweepSpec out;
  if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty())
    throw InputError("name", "a sweep needs a non-empty string \"name\" (" + source + ")");
  out.name = j["name"].get<std::string>();
  for (char c : out.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
      throw InputError("name", "may hold letters, digits, '-' and '_' only (got \"" + out.name + "\")");
  out.comment = j.value("comment", "");

  // run settings shared by every point
  ShearRunSpec base;
  base.strain = 15.0;
  base.skin = std::numeric_limits<double>::quiet_NaN();  // unless "skin" is given: chosen per state point
  std::vector<std::uint64_t> seeds{1};
  read_run(j.value("run", nlohmann::json::object()), "run.", source, base, seeds);

  // state points: a product grid, an explicit list, or both; a listed point may carry run
  // settings of its own over the sweep's (a longer run where the start of shear is slow, say)
  struct Point {
    double I, K;
    ShearRunSpec run;
    std::vector<std::uint64_t> seeds;
  };
  std::vector<Point> points;
  if (j.contains("grid")) {
    const auto& g = j["grid"];
    if (!g.is_object()) throw InputError("grid", "must be an object {\"I\": [...], \"K\": [...]}");
    refuse_unknown(g, {"I", "K"}, "grid.", source);
    if (!g.contains("I") || !g.contains("K")) throw InputError("grid", "needs both \"I\" and \"K\" lists");
    for (double I : numbers(g["I"], "grid.I", source))
      for (double K : numbers(g["K"], "grid.K", source)) points.push_back({I, K, base, seeds});
  }
  if (j.contains("points")) {
    if (!j["points"].is_array()) throw InputError("points", "must be a list of {\"I\", \"K\"} objects");
    for (std::size_t k = 0; k < j["points"].size(); ++k) {
      const auto& p = j["points"][k];
      const std::string where = "points[" + std::to_string(k) + "]";
      if (!p.is_object() || !p.contains("I") || !p.contains("K"))
        throw InputError(where, "must be {\"I\": ..., \"K\": ...}");
      refuse_unknown(p, {"I", "K", "run"}, where + ".", source);
      Point point{number(p["I"], where + ".I", source), number(p["K"], where + ".K", source), base, seeds};
      if (p.contains("run")) read_run(p["run"], where + ".run.", source, point.run, point.seeds);
      points.push_back(std::move(point));
    }
  }
  if (points.empty()) throw InputError("grid", source + " names no state point (give \"grid\" or \"points\")");

  // a state point and seed once only, whatever its run settings: two records of one point
  // would be averaged as if they were two seeds
  std::set<std::tuple<double, double, std::uint64_t>> named;
  for (const Point& p : points)
    for (std::uint64_t seed : p.seeds) {
      SweepJob job;
      job.spec = p.run;
      job.spec.inertial_number = p.I;
      job.spec.softness = p.K;
      job.spec.seed = seed;
      try {
        validate_choosing_skin(job.spec);  // no "skin": the state point's
      } catch (const InputError& e) {
        // the flag names of `run` become the sweep's keys
        throw InputError("point (I=" + std::to_string(p.I) + ", K=" + std::to_string(p.K) + ")", e.what());
      }
      job.key = job_parameters(job.spec).dump();
      if (!named.insert({p.I, p.K, seed}).second)
        throw InputError("points", "duplicate state point I=" + std::to_string(p.I) + ", K=" + std::to_string(p.K) +
                                       ", seed=" + std::to_string(seed) + " in " + source);
      job.predicted_cost = predicted_particle_steps(job.spec);
      out.jobs.push_back(std::move(job));
    }
  return out;
}

SweepSpec load_sweep(const std::string& path) { return parse_sweep(read_json_file(path, "sweep"), path); }

}  // namespace grainflow
