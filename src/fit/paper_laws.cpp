#include "grainflow/fit/paper_laws.hpp"

#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <map>
#include <set>

#include "grainflow/fit/least_squares.hpp"
#include "grainflow/fit/local_exponents.hpp"
#include "grainflow/run/finite_size.hpp"
#include "grainflow/sweep/record_parts.hpp"

namespace grainflow {

namespace {

// a PDF as the collapse reads it: the centres and densities of its bins of >= 10 counts
struct DigestPdf {
  std::vector<double> x, density;
  bool have = false;
};

struct Point {
  double I, K;
  std::uint64_t seed;
  const nlohmann::json* obs;
  DigestPdf abs_fy, vy;  // from the record's fit digest (sweep/record_parts.hpp)
};

DigestPdf digest_pdf(const nlohmann::json& digest, const char* name) {
  DigestPdf d;
  if (!digest.is_object() || !digest.contains(name)) return d;
  d.x = digest[name]["x"].get<std::vector<double>>();
  d.density = digest[name]["density"].get<std::vector<double>>();
  d.have = true;
  return d;
}

bool have(const Point& p, const char* name) {
  const auto& o = (*p.obs)[name];
  return o.is_object() && o["value"].is_number() && o["stderr"].is_number() && o["stderr"].get<double>() > 0.0;
}
double val(const Point& p, const char* name) { return (*p.obs)[name]["value"].get<double>(); }
double err(const Point& p, const char* name) { return (*p.obs)[name]["stderr"].get<double>(); }

nlohmann::json where(const Point& p, const std::string& reason) {
  return {{"I", p.I}, {"K", p.K}, {"seed", p.seed}, {"reason", reason}};
}

// A model row: regressors x, response y and its standard error, or a reason to leave it out.
struct Row {
  std::vector<double> x;
  double y = 0.0, sigma = 0.0;
  std::string skip;
};
using RowOf = std::function<Row(const Point&)>;

struct ParamSpec {
  std::string name;
  bool exponentiate;  // a log prefactor reported as exp(value)
  nlohmann::json paper;
};

nlohmann::json fit_law(const std::string& law, const std::vector<Point>& pts, const RowOf& row_of,
                       const std::vector<ParamSpec>& params, int resamples, std::uint64_t seed) {
  nlohmann::json out = {{"law", law}, {"left_out", nlohmann::json::array()}};
  std::vector<Row> rows;
  std::set<double> Ks, Is;
  for (const Point& p : pts) {
    Row r = row_of(p);
    if (!r.skip.empty()) {
      out["left_out"].push_back(where(p, r.skip));
      continue;
    }
    Ks.insert(p.K);
    Is.insert(p.I);
    rows.push_back(std::move(r));
  }
  const std::size_t np = params.size();
  out["points_used"] = rows.size();
  if (rows.size() < np + 1) {
    out["message"] = "needs at least " + std::to_string(np + 1) + " usable points, has " + std::to_string(rows.size());
    return out;
  }
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(np));
  Eigen::VectorXd y(X.rows()), s(X.rows());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (std::size_t c = 0; c < np; ++c) X(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = rows[k].x[c];
    y(static_cast<Eigen::Index>(k)) = rows[k].y;
    s(static_cast<Eigen::Index>(k)) = rows[k].sigma;
  }
  const LinearFit f = weighted_least_squares(X, y, s);
  if (!f.ok) {
    out["message"] = "the points do not determine the parameters (need distinct I" +
                     std::string(np > 2 ? " and K" : "") + " values: " + std::to_string(Is.size()) + " I, " +
                     std::to_string(Ks.size()) + " K)";
    return out;
  }
  const BootstrapInterval b = bootstrap(X, y, s, resamples, seed);
  for (std::size_t c = 0; c < np; ++c) {
    const auto k = static_cast<Eigen::Index>(c);
    double v = f.beta(k), lo = v - f.ci95_halfwidth(static_cast<int>(c)),
           hi = v + f.ci95_halfwidth(static_cast<int>(c));
    double blo = b.low[c], bhi = b.high[c];
    if (params[c].exponentiate) {
      v = std::exp(v), lo = std::exp(lo), hi = std::exp(hi), blo = std::exp(blo), bhi = std::exp(bhi);
    }
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    out["parameters"][params[c].name] = {{"value", v},
                                         {"ci95_low", lo},
                                         {"ci95_high", hi},
                                         {"bootstrap_low", num(blo)},
                                         {"bootstrap_high", num(bhi)},
                                         {"paper", params[c].paper}};
  }
  // scatter: rms of the residuals relative to the errors, and relative to the data
  double rel = 0.0;
  for (Eigen::Index k = 0; k < X.rows(); ++k) {
    const double r = y(k) - X.row(k).dot(f.beta);
    rel += r * r;
  }
  out["chi2_reduced"] = f.reduced_chi2();
  out["dof"] = f.dof;
  out["rms_residual"] = std::sqrt(rel / static_cast<double>(X.rows()));
  out["bootstrap_resamples"] = b.resamples;
  return out;
}

// ln y = ln c + a ln K + b ln I (the K term optional)
RowOf log_power_law(const char* name, bool with_K, std::function<double(const Point&)> shift = {}) {
  return [=](const Point& p) {
    Row r;
    if (!have(p, name)) {
      r.skip = std::string(name) + " not measured";
      return r;
    }
    const double v = val(p, name) - (shift ? shift(p) : 0.0);
    if (!(v > 0.0)) {
      r.skip = std::string(name) + (shift ? " - 1" : "") + " is not positive";
      return r;
    }
    r.x = {1.0};
    if (with_K) r.x.push_back(std::log(p.K));
    r.x.push_back(std::log(p.I));
    r.y = std::log(v);
    r.sigma = err(p, name) / v;  // error of ln v
    return r;
  };
}

double F_model(const Point& p) { return 1.0 + 2.5 * std::pow(p.K, -0.25) * std::pow(p.I, 0.75); }

// ln of a PDF rescaled by `scale` (x -> x/scale, p -> p scale) at x, linear between the bin
// centres holding >= 10 counts (those the digest keeps); NaN outside them
double log_pdf_at(const DigestPdf& pdf, double scale, double x) {
  double x0 = NAN, y0 = NAN;
  for (std::size_t b = 0; b < pdf.density.size(); ++b) {
    const double xc = pdf.x[b] / scale;
    const double yc = std::log(pdf.density[b] * scale);
    if (xc >= x && std::isfinite(x0)) return y0 + (yc - y0) * (x - x0) / (xc - x0);
    if (xc >= x) return NAN;
    x0 = xc;
    y0 = yc;
  }
  return NAN;
}

// How well PDFs rescaled by a modelled width collapse: at each x of a grid, the standard
// deviation of ln p across records (>= 3 records); the mean of those over the grid.
nlohmann::json collapse(const std::vector<Point>& pts, DigestPdf Point::*pdf, const std::vector<double>& grid,
                        const std::function<double(const Point&)>& scale) {
  std::vector<double> s1(grid.size(), 0.0), s2(grid.size(), 0.0);
  std::vector<int> n(grid.size(), 0);
  for (const Point& p : pts) {
    if (!(p.*pdf).have) continue;
    const double sc = scale(p);
    for (std::size_t g = 0; g < grid.size(); ++g) {
      const double y = log_pdf_at(p.*pdf, sc, grid[g]);
      if (!std::isfinite(y)) continue;
      s1[g] += y;
      s2[g] += y * y;
      ++n[g];
    }
  }
  std::vector<double> spreads;
  for (std::size_t g = 0; g < grid.size(); ++g)
    if (n[g] >= 3) spreads.push_back(std::sqrt(std::max(0.0, (s2[g] - s1[g] * s1[g] / n[g]) / (n[g] - 1))));
  if (spreads.empty()) return {{"message", "needs PDFs of at least 3 records"}};
  double m = 0;
  for (double v : spreads) m += v;
  return {{"mean_log_spread", m / static_cast<double>(spreads.size())}, {"x", grid}, {"log_spread", spreads}};
}

// Why a record cannot test the paper's laws, which assume steady homogeneous shear, or "" if
// it can: its `homogeneity` verdict (run/profile_layers.hpp), or for a record written before
// the verdict existed, the same profile thresholds applied to its velocity profile.
std::string inhomogeneity(const nlohmann::json& res, const nlohmann::json* digest) {
  if (res.contains("homogeneity")) {
    const auto& h = res["homogeneity"];
    if (h.value("homogeneous", true)) return "";
    std::string why = "not homogeneous:";
    for (const auto& r : h.value("reasons", nlohmann::json::array())) {
      why += ' ';
      why += r.get<std::string>();
      why += ';';
    }
    return why;
  }
  if (!digest || !digest->contains("velocity_profile")) return "";
  const auto& v = (*digest)["velocity_profile"];
  constexpr double kSlope = 0.05, kDeviation = 0.03;  // kMaxSlopeError, kMaxProfileDeviation
  const double slope = v.value("slope_over_gd", 1.0), dev = v.value("max_deviation_over_gd_ly", 0.0);
  if (std::abs(slope - 1.0) <= kSlope && dev <= kDeviation) return "";
  char buf[160];
  std::snprintf(buf, sizeof buf, "not homogeneous: profile slope %.3f x gammadot, deviation %.3f gammadot Ly", slope,
                dev);
  return buf;
}

}  // namespace

nlohmann::json fit_paper_laws(const nlohmann::json& db, int resamples, std::uint64_t seed, bool leave_out_small_cells) {
  std::vector<Point> pts;
  std::deque<nlohmann::json> digests;  // of records given whole (no "fit_digest"), made here
  nlohmann::json skipped = nlohmann::json::array(), small_cells = nlohmann::json::array();
  for (const auto& r : db.at("records")) {
    const auto& p = r.at("parameters");
    const auto entry = [&p](const std::string& reason) {
      return nlohmann::json{{"I", p["I"]}, {"K", p["K"]}, {"seed", p["seed"]}, {"reason", reason}};
    };
    if (r.value("status", "") != "completed") {
      skipped.push_back(entry("run " + r.value("status", "?")));
      continue;
    }
    const auto& res = r["result"];
    // a run with no steady state (drifting halves, docs/robustness.md) measures no law
    const nlohmann::json* drift = res.contains("steady_state") ? &res["steady_state"] : nullptr;
    if (drift && drift->contains("drift") && !(*drift)["drift"].value("stationary", true)) {
      skipped.push_back(entry("no steady state (drift)"));
      continue;
    }
    // nor does a flow that is not homogeneous (docs/model.md "Homogeneity")
    const nlohmann::json* digest =
        r.contains("fit_digest") ? &r["fit_digest"] : &digests.emplace_back(fit_digest_of(r));
    if (const std::string why = inhomogeneity(res, digest); !why.empty()) {
      skipped.push_back(entry(why));
      continue;
    }
    // a cell too small for the laws at its I (docs/model.md section 16): flagged, or left out
    if (const std::string why = too_small_reason(res); !why.empty()) {
      small_cells.push_back(entry(why));
      small_cells.back()["N"] = p.value("N", 0);
      if (leave_out_small_cells) {
        skipped.push_back(entry(why));
        continue;
      }
    }
    pts.push_back({p["I"].get<double>(), p["K"].get<double>(), p["seed"].get<std::uint64_t>(), &res["observables"],
                   digest_pdf(*digest, "abs_fy"), digest_pdf(*digest, "vy")});
  }
  nlohmann::json laws;
  const nlohmann::json none = nullptr;
  laws["acceleration"] =
      fit_law("da_over_dgd2 = c_a K^n_aK I^n_aI", pts, log_power_law("da_over_dgd2", true),
              {{"c_a", true, none}, {"n_aK", false, -0.25}, {"n_aI", false, -1.25}}, resamples, seed);
  laws["force"] = fit_law(
      "F = 1 + alpha K^-1/4 I^3/4", pts,
      [](const Point& p) {
        Row r;
        if (!have(p, "F")) {
          r.skip = "F not measured";
          return r;
        }
        r.x = {std::pow(p.K, -0.25) * std::pow(p.I, 0.75)};
        r.y = val(p, "F") - 1.0;
        r.sigma = err(p, "F");
        return r;
      },
      {{"alpha", false, 2.5}}, resamples, seed);
  laws["force_free"] =
      fit_law("F - 1 = alpha' K^a I^b", pts, log_power_law("F", true, [](const Point&) { return 1.0; }),
              {{"alpha_free", true, 2.5}, {"a", false, -0.25}, {"b", false, 0.75}}, resamples, seed);
  laws["velocity"] = fit_law("dv_over_gd = c_v I^n_v", pts, log_power_law("dv_over_gd", false),
                             {{"c_v", true, 0.5}, {"n_v", false, -0.5}}, resamples, seed);
  laws["velocity_K"] = fit_law("dv_over_gd = c K^m I^n", pts, log_power_law("dv_over_gd", true),
                               {{"c", true, none}, {"m_vK", false, 0.0}, {"n", false, -0.5}}, resamples, seed);
  laws["persistence"] = fit_law("Psi_gd = c_Psi I^n_Psi", pts, log_power_law("Psi_gd", false),
                                {{"c_Psi", true, 0.35}, {"n_Psi", false, 0.5}}, resamples, seed);
  laws["persistence_K"] = fit_law("Psi_gd = c K^m I^n", pts, log_power_law("Psi_gd", true),
                                  {{"c", true, none}, {"m_PsiK", false, 0.0}, {"n", false, 0.5}}, resamples, seed);
  // an exponential tail rescaled by another width keeps its shape: beta' = beta delta f_model / delta f
  laws["tail"] = fit_law(
      "beta (force tail rescaled by the modelled delta f)", pts,
      [](const Point& p) {
        Row r;
        if (!have(p, "beta") || !have(p, "F")) {
          r.skip = "beta or F not measured";
          return r;
        }
        const double ratio = F_model(p) / val(p, "F");
        r.x = {1.0};
        r.y = val(p, "beta") * ratio;
        r.sigma = err(p, "beta") * ratio;
        return r;
      },
      {{"beta", false, 1.4}}, resamples, seed);
  laws["force_acceleration"] = fit_law(
      "F - 1 = s A (paper eq. 2: s = 1)", pts,
      [](const Point& p) {
        Row r;
        if (!have(p, "F") || !have(p, "A")) {
          r.skip = "F or A not measured";
          return r;
        }
        r.x = {val(p, "A")};
        r.y = val(p, "F") - 1.0;
        r.sigma = std::hypot(err(p, "F"), err(p, "A"));
        return r;
      },
      {{"s", false, 1.0}}, resamples, seed);
  laws["acceleration_velocity"] = fit_law(
      "delta a = c delta v / sqrt(t_c Psi), t_c = sqrt(K) t_i (paper eq. 8)", pts,
      [](const Point& p) {
        Row r;
        if (!have(p, "A") || !have(p, "dv_over_gd") || !have(p, "Psi_gd")) {
          r.skip = "A, dv_over_gd or Psi_gd not measured";
          return r;
        }
        const double dv = val(p, "dv_over_gd") * p.I, psi = val(p, "Psi_gd") / p.I, tc = std::sqrt(p.K);
        r.x = {dv / std::sqrt(tc * psi)};
        r.y = val(p, "A");
        r.sigma = err(p, "A");
        return r;
      },
      {{"c", false, nullptr}}, resamples, seed);

  // the collapse of the rescaled PDFs (paper's Fig. 4): |f_y| by the modelled delta f, v_y by
  // the modelled delta v = 0.5 I^-1/2 gd d; also by the measured widths, for comparison
  const std::vector<double> fgrid = {0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0};
  const std::vector<double> vgrid = {-2.5, -2.0, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5};
  laws["collapse"] = {
      {"law", "spread of ln PDF across records after rescaling (0: perfect collapse)"},
      {"force_by_modelled_delta_f", collapse(pts, &Point::abs_fy, fgrid, [](const Point& p) { return F_model(p); })},
      {"force_by_measured_delta_f",
       collapse(pts, &Point::abs_fy, fgrid, [](const Point& p) { return have(p, "F") ? val(p, "F") : NAN; })},
      {"velocity_by_modelled_delta_v",
       collapse(pts, &Point::vy, vgrid, [](const Point& p) { return 0.5 * std::pow(p.I, -0.5) * p.I; })},
      {"velocity_by_measured_delta_v", collapse(pts, &Point::vy, vgrid, [](const Point& p) {
         return have(p, "dv_over_gd") ? val(p, "dv_over_gd") * p.I : NAN;
       })}};

  // the local exponents between neighbouring state points, where the global fits' chi^2 says
  // the laws curve: {quantity: {along_I, along_K}} with the paper's exponents beside them
  nlohmann::json local;
  const struct {
    const char* quantity;
    const char* observable;
    double shift;  // F - 1: the paper's law is for the excess over the quasi-static F = 1
    nlohmann::json paper_I, paper_K;
  } quantities[] = {{"dv_over_gd", "dv_over_gd", 0.0, -0.5, 0.0},
                    {"Psi_gd", "Psi_gd", 0.0, 0.5, 0.0},
                    {"da_over_dgd2", "da_over_dgd2", 0.0, -1.25, -0.25},
                    {"F_minus_1", "F", 1.0, 0.75, -0.25}};
  for (const auto& q : quantities) {
    std::vector<MeasuredPoint> m;
    for (const Point& p : pts)
      if (have(p, q.observable)) m.push_back({p.I, p.K, val(p, q.observable) - q.shift, err(p, q.observable)});
    local[q.quantity] = local_exponents(m, q.paper_I, q.paper_K);
  }

  nlohmann::json out;
  out["schema"] = "grainflow.fit/1";
  out["local_exponents"] = local;
  out["records_used"] = pts.size();
  out["records_left_out"] = skipped;
  out["small_cells"] = small_cells;
  out["small_cells_left_out"] = leave_out_small_cells;
  out["laws"] = laws;
  // the headline parameters, {"value", "ci95_low", "ci95_high"} or null when a law could not be fitted
  const std::vector<std::pair<const char*, const char*>> headline = {
      {"alpha", "force"},  {"n_aK", "acceleration"}, {"n_aI", "acceleration"}, {"c_v", "velocity"},
      {"n_v", "velocity"}, {"c_Psi", "persistence"}, {"n_Psi", "persistence"}, {"beta", "tail"}};
  for (const auto& [name, law] : headline) {
    const auto& l = laws[law];
    out[name] = l.contains("parameters") ? nlohmann::json{{"value", l["parameters"][name]["value"]},
                                                          {"ci95_low", l["parameters"][name]["ci95_low"]},
                                                          {"ci95_high", l["parameters"][name]["ci95_high"]}}
                                         : nlohmann::json(nullptr);
  }
  return out;
}

std::string fit_table(const nlohmann::json& fit) {
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-62s %-11s %10s  %-23s %8s %6s %8s\n", "law", "parameter", "value", "95% interval",
                "paper", "points", "chi2/dof");
  s += buf;
  for (const auto& [key, law] : fit["laws"].items()) {
    if (key == "collapse") {
      for (const char* c : {"force_by_modelled_delta_f", "force_by_measured_delta_f", "velocity_by_modelled_delta_v",
                            "velocity_by_measured_delta_v"}) {
        const auto& e = law[c];
        std::snprintf(buf, sizeof buf, "%-62s %s\n", (std::string("collapse of PDFs, ") + c).c_str(),
                      e.contains("mean_log_spread")
                          ? ("mean spread of ln p = " + std::to_string(e["mean_log_spread"].get<double>())).c_str()
                          : e.value("message", "").c_str());
        s += buf;
      }
      continue;
    }
    if (!law.contains("parameters")) {
      std::snprintf(buf, sizeof buf, "%-62s %s\n", law["law"].get<std::string>().c_str(),
                    ("not fitted: " + law.value("message", "")).c_str());
      s += buf;
      continue;
    }
    bool first = true;
    for (const auto& [name, p] : law["parameters"].items()) {
      const std::string paper = p["paper"].is_null() ? "-" : std::to_string(p["paper"].get<double>()).substr(0, 6);
      char ci[64];
      std::snprintf(ci, sizeof ci, "[%.4g, %.4g]", p["ci95_low"].get<double>(), p["ci95_high"].get<double>());
      std::snprintf(buf, sizeof buf, "%-62s %-11s %10.4g  %-23s %8s %6zu %8.3g\n",
                    first ? law["law"].get<std::string>().c_str() : "", name.c_str(), p["value"].get<double>(), ci,
                    paper.c_str(), law["points_used"].get<std::size_t>(), law["chi2_reduced"].get<double>());
      s += buf;
      first = false;
    }
    (void)key;
  }
  // the local exponents along I, one line per quantity and K
  if (fit.contains("local_exponents")) {
    s += "\nlocal exponents d ln y / d ln I between neighbouring I (95% interval; the paper's exponent):\n";
    for (const auto& [quantity, l] : fit["local_exponents"].items()) {
      std::map<double, std::string> by_K;
      for (const auto& e : l["along_I"]) {
        std::snprintf(buf, sizeof buf, "  %g-%g: %+.3f [%+.3f, %+.3f]", e["from"].get<double>(), e["to"].get<double>(),
                      e["exponent"].get<double>(), e["ci95_low"].get<double>(), e["ci95_high"].get<double>());
        by_K[e["K"].get<double>()] += buf;
      }
      for (const auto& [K, line] : by_K) {
        const auto& first = l["along_I"][0]["paper"];
        std::snprintf(buf, sizeof buf, "%-13s K = %-7g (paper %s):", quantity.c_str(), K,
                      first.is_null() ? "-" : first.dump().c_str());
        s += buf + line + "\n";
      }
    }
  }
  const auto& out = fit.value("records_left_out", nlohmann::json::array());
  if (!out.empty()) {
    s += "records left out of every law (" + std::to_string(out.size()) + "):\n";
    for (const auto& r : out) {
      std::snprintf(buf, sizeof buf, "  I = %-8g K = %-8g seed %-4s %s\n", r["I"].get<double>(), r["K"].get<double>(),
                    r["seed"].dump().c_str(), r.value("reason", "").c_str());
      s += buf;
    }
  }
  const auto& small = fit.value("small_cells", nlohmann::json::array());
  if (!small.empty() && !fit.value("small_cells_left_out", false))
    s += std::to_string(small.size()) +
         " records fitted in cells the finite-size verdict calls too small (docs/model.md section 16): their "
         "observables are partly the cell's\n";
  return s;
}

}  // namespace grainflow
