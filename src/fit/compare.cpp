#include "grainflow/fit/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

#include "grainflow/fit/chi_square.hpp"
#include "grainflow/fit/paper_laws.hpp"

namespace grainflow {

namespace {

// the observables compared: what the paper measures, and the rheology
const char* const kObservables[] = {"F", "dv_over_gd", "A", "da_over_dgd2", "Psi_gd", "mu_eff", "phi"};

struct Estimate {
  double value = 0.0, stderr_ = 0.0;
  bool have = false;
};

struct Point {
  std::map<std::string, Estimate> obs;
  int records = 0;
};

using PointKey = std::pair<double, double>;  // (I, K)

// completed records by state point, several seeds averaged (standard error of the mean of
// independent runs: sqrt(sum se^2) / n); also the run settings seen, for what differs
std::map<PointKey, Point> points_of(const nlohmann::json& db, std::map<std::string, std::set<std::string>>& settings) {
  std::map<PointKey, std::vector<const nlohmann::json*>> by;
  for (const auto& r : db["records"]) {
    if (!r.is_object() || r.value("status", "") != "completed") continue;
    const auto& p = r["parameters"];
    by[{p["I"].get<double>(), p["K"].get<double>()}].push_back(&r);
    for (auto it = p.begin(); it != p.end(); ++it)
      if (it.key() != "I" && it.key() != "K" && it.key() != "seed") {
        char num[32];
        if (it.value().is_number()) std::snprintf(num, sizeof num, "%g", it.value().get<double>());
        settings[it.key()].insert(it.value().is_number() ? std::string(num) : it.value().dump());
      }
  }
  std::map<PointKey, Point> out;
  for (const auto& [key, recs] : by) {
    Point pt;
    pt.records = static_cast<int>(recs.size());
    for (const char* o : kObservables) {
      double sum = 0.0, var = 0.0;
      int n = 0;
      bool errors = true;
      for (const nlohmann::json* r : recs) {
        const auto& e = (*r)["result"]["observables"];
        if (!e.contains(o) || e[o]["value"].is_null()) continue;
        sum += e[o]["value"].get<double>();
        if (e[o]["stderr"].is_null())
          errors = false;
        else
          var += std::pow(e[o]["stderr"].get<double>(), 2);
        ++n;
      }
      if (n == 0) continue;
      Estimate est;
      est.have = true;
      est.value = sum / n;
      est.stderr_ = errors ? std::sqrt(var) / n : NAN;
      pt.obs[o] = est;
    }
    out[key] = pt;
  }
  return out;
}

std::string point_name(const PointKey& k) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "I=%g K=%g", k.first, k.second);
  return buf;
}

}  // namespace

nlohmann::json compare_databases(const nlohmann::json& a, const nlohmann::json& b, const CompareOptions& opt) {
  std::map<std::string, std::set<std::string>> set_a, set_b;
  const auto pa = points_of(a, set_a), pb = points_of(b, set_b);
  nlohmann::json out = {{"schema", "grainflow.compare/1"},
                          {"z_limit", opt.z_limit},
                          {"rms_limit", opt.rms_limit > 0.0 ? nlohmann::json(opt.rms_limit) : nlohmann::json(nullptr)},
                          {"rms_false_alarm", opt.rms_false_alarm},
                          {"rms_error_scale", opt.rms_error_scale}};
  std::vector<PointKey> common;
  nlohmann::json only_a = nlohmann::json::array(), only_b = nlohmann::json::array();
  for (const auto& [k, p] : pa)
    if (pb.count(k))
      common.push_back(k);
    else
      only_a.push_back({{"I", k.first}, {"K", k.second}});
  for (const auto& [k, p] : pb)
    if (!pa.count(k)) only_b.push_back({{"I", k.first}, {"K", k.second}});
  out["points"] = {{"common", common.size()}, {"only_a", only_a}, {"only_b", only_b}};

  // run settings that are not the same in both (e.g. nc 20 against 50)
  nlohmann::json differ = nlohmann::json::array();
  std::set<std::string> names;
  for (const auto& [k, v] : set_a) names.insert(k);
  for (const auto& [k, v] : set_b) names.insert(k);
  for (const std::string& n : names) {
    const auto ia = set_a.find(n), ib = set_b.find(n);
    const std::set<std::string> va = ia == set_a.end() ? std::set<std::string>{} : ia->second;
    const std::set<std::string> vb = ib == set_b.end() ? std::set<std::string>{} : ib->second;
    if (va != vb) differ.push_back({{"setting", n}, {"a", va}, {"b", vb}});
  }
  out["settings_differ"] = differ;

  // z per point and observable
  nlohmann::json obs = nlohmann::json::object(), beyond = nlohmann::json::array();
  // every common point's observables: A, B, B's deviation from A in percent and in combined errors
  nlohmann::json by_point = nlohmann::json::array();
  for (const PointKey& k : common) {
    nlohmann::json row = {{"I", k.first}, {"K", k.second}, {"observables", nlohmann::json::object()}};
    for (const char* o : kObservables) {
      const auto ea = pa.at(k).obs.find(o), eb = pb.at(k).obs.find(o);
      if (ea == pa.at(k).obs.end() || eb == pb.at(k).obs.end()) continue;
      const double se = std::hypot(ea->second.stderr_, eb->second.stderr_);
      const double d = eb->second.value - ea->second.value;
      row["observables"][o] = {{"a", ea->second.value},
                               {"b", eb->second.value},
                               {"deviation_percent", ea->second.value != 0.0 ? 100.0 * d / ea->second.value : NAN},
                               {"z", se > 0.0 ? d / se : NAN}};
    }
    by_point.push_back(std::move(row));
  }
  out["by_point"] = by_point;
  bool agree = !common.empty();
  std::vector<std::string> reasons;
  for (const char* o : kObservables) {
    double sum2 = 0.0, worst = 0.0;
    int n = 0;
    PointKey at{};
    for (const PointKey& k : common) {
      const auto ea = pa.at(k).obs.find(o), eb = pb.at(k).obs.find(o);
      if (ea == pa.at(k).obs.end() || eb == pb.at(k).obs.end()) continue;
      const double se = std::hypot(ea->second.stderr_, eb->second.stderr_);
      if (!(se > 0.0) || !std::isfinite(se)) continue;
      const double z = (eb->second.value - ea->second.value) / se;
      sum2 += z * z;
      ++n;
      if (std::abs(z) > std::abs(worst)) worst = z, at = k;
      if (std::abs(z) > opt.z_limit)
        beyond.push_back({{"I", k.first},
                          {"K", k.second},
                          {"observable", o},
                          {"z", z},
                          {"a", ea->second.value},
                          {"b", eb->second.value}});
    }
    if (n == 0) continue;
    const double rms = std::sqrt(sum2 / n);
    const double limit =
        opt.rms_limit > 0.0 ? opt.rms_limit : opt.rms_error_scale * rms_z_bound(opt.rms_false_alarm, n);
    obs[o] = {{"rms_z", rms},
              {"rms_limit", limit},
              {"max_abs_z", std::abs(worst)},
              {"z_at_max", worst},
              {"at", {{"I", at.first}, {"K", at.second}}},
              {"n", n}};
    if (rms > limit) {
      agree = false;
      char buf[128];
      std::snprintf(buf, sizeof buf, "%s: rms z %.2f over %d points (bound %.2f)", o, rms, n, limit);
      reasons.push_back(buf);
    }
  }
  out["observables"] = obs;
  out["beyond"] = beyond;
  for (const auto& e : beyond) {
    agree = false;
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s at %s: z = %.1f", e["observable"].get<std::string>().c_str(),
                  point_name({e["I"].get<double>(), e["K"].get<double>()}).c_str(), e["z"].get<double>());
    reasons.push_back(buf);
  }

  // the paper's laws fitted to each: do the parameters' 95% intervals overlap?
  const nlohmann::json fa = fit_paper_laws(a, opt.bootstrap), fb = fit_paper_laws(b, opt.bootstrap);
  nlohmann::json laws = nlohmann::json::array();
  for (auto it = fa["laws"].begin(); it != fa["laws"].end(); ++it) {
    if (!it.value().contains("parameters") || !fb["laws"].contains(it.key())) continue;
    const auto& lb = fb["laws"][it.key()];
    for (auto p = it.value()["parameters"].begin(); p != it.value()["parameters"].end(); ++p) {
      const auto& x = p.value();
      if (!lb.contains("parameters") || !lb["parameters"].contains(p.key())) {
        laws.push_back({{"law", it.key()}, {"parameter", p.key()}, {"a", x}, {"b", nullptr}, {"overlap", nullptr}});
        continue;
      }
      const auto& y = lb["parameters"][p.key()];
      if (x["ci95_low"].is_null() || y["ci95_low"].is_null()) continue;
      const bool overlap = x["ci95_low"].get<double>() <= y["ci95_high"].get<double>() &&
                           y["ci95_low"].get<double>() <= x["ci95_high"].get<double>();
      auto brief = [](const nlohmann::json& e) {
        return nlohmann::json{{"value", e["value"]}, {"ci95_low", e["ci95_low"]}, {"ci95_high", e["ci95_high"]}};
      };
      laws.push_back(
          {{"law", it.key()}, {"parameter", p.key()}, {"a", brief(x)}, {"b", brief(y)}, {"overlap", overlap}});
      if (!overlap) {
        agree = false;
        reasons.push_back("law " + it.key() + ", " + p.key() + ": the 95% intervals do not overlap");
      }
    }
  }
  out["laws"] = laws;
  out["agree"] = agree;
  std::string verdict;
  if (common.empty())
    verdict = "nothing to compare: no state point is completed in both";
  else if (agree) {
    char limit[16];
    std::snprintf(limit, sizeof limit, "%g", opt.z_limit);
    verdict = "agree within errors: " + std::to_string(common.size()) +
              " state points, no observable beyond |z| = " + limit + ", every fitted parameter's 95% interval overlaps";
  } else {
    verdict = "differ: ";
    for (std::size_t k = 0; k < reasons.size(); ++k) {
      if (k) verdict += "; ";
      verdict += reasons[k];
    }
  }
  out["verdict"] = verdict;
  return out;
}

std::string compare_report(const nlohmann::json& c, const std::string& name_a, const std::string& name_b) {
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "A = %s\nB = %s\n%zu state points completed in both", name_a.c_str(), name_b.c_str(),
                c["points"]["common"].get<std::size_t>());
  s += buf;
  if (!c["points"]["only_a"].empty() || !c["points"]["only_b"].empty()) {
    std::snprintf(buf, sizeof buf, " (%zu only in A, %zu only in B)", c["points"]["only_a"].size(),
                  c["points"]["only_b"].size());
    s += buf;
  }
  s += "\n";
  for (const auto& d : c["settings_differ"]) {
    std::string va, vb;
    for (const auto& v : d["a"]) {
      if (!va.empty()) va += ",";
      va += v.get<std::string>();
    }
    for (const auto& v : d["b"]) {
      if (!vb.empty()) vb += ",";
      vb += v.get<std::string>();
    }
    const std::string name = d["setting"].get<std::string>();
    s += "settings differ: ";
    s += name;
    s += " = ";
    s += va.empty() ? "-" : va;
    s += " in A, ";
    s += vb.empty() ? "-" : vb;
    s += " in B\n";
  }
  s += "\nz = (B - A) / hypot(stderr_A, stderr_B) per state point (rms about 1 if nothing moved)\n";
  std::snprintf(buf, sizeof buf, "%-14s %7s %7s %9s  %-18s %s\n", "observable", "rms z", "bound", "max |z|", "at",
                "points");
  s += buf;
  for (auto it = c["observables"].begin(); it != c["observables"].end(); ++it) {
    const auto& o = it.value();
    char at[64];
    if (o["max_abs_z"].get<double>() > 0.0)
      std::snprintf(at, sizeof at, "I=%g K=%g", o["at"]["I"].get<double>(), o["at"]["K"].get<double>());
    else
      std::snprintf(at, sizeof at, "-");
    std::snprintf(buf, sizeof buf, "%-14s %7.2f %7.2f %9.2f  %-18s %d\n", it.key().c_str(), o["rms_z"].get<double>(),
                  o["rms_limit"].get<double>(), o["max_abs_z"].get<double>(), at, o["n"].get<int>());
    s += buf;
  }
  if (c.contains("by_point") && !c["by_point"].empty()) {
    s += "\nper state point: B's deviation from A in percent (and in combined standard errors, z)\n";
    std::snprintf(buf, sizeof buf, "%-20s", "point");
    s += buf;
    for (const auto& [name, _] : c["by_point"][0]["observables"].items()) {
      std::snprintf(buf, sizeof buf, " %17s", name.c_str());
      s += buf;
    }
    s += "\n";
    for (const auto& row : c["by_point"]) {
      std::snprintf(buf, sizeof buf, "I=%-7g K=%-8g", row["I"].get<double>(), row["K"].get<double>());
      s += buf;
      for (const auto& [name, e] : row["observables"].items()) {
        const double dev = e["deviation_percent"].is_number() ? e["deviation_percent"].get<double>() : NAN;
        const double z = e["z"].is_number() ? e["z"].get<double>() : NAN;
        std::snprintf(buf, sizeof buf, " %+8.2f%% (%+5.1f)", dev, z);
        s += buf;
      }
      s += "\n";
    }
  }
  if (!c["laws"].empty()) {
    s += "\nfitted laws (95% intervals)\n";
    std::snprintf(buf, sizeof buf, "%-22s %-11s %-30s %-30s %s\n", "law", "parameter", "A", "B", "overlap");
    s += buf;
    auto interval = [](const nlohmann::json& e) {
      if (e.is_null()) return std::string("not fitted");
      char b[64];
      std::snprintf(b, sizeof b, "%.4g [%.4g, %.4g]", e["value"].get<double>(), e["ci95_low"].get<double>(),
                    e["ci95_high"].get<double>());
      return std::string(b);
    };
    for (const auto& l : c["laws"]) {
      std::snprintf(buf, sizeof buf, "%-22s %-11s %-30s %-30s %s\n", l["law"].get<std::string>().c_str(),
                    l["parameter"].get<std::string>().c_str(), interval(l["a"]).c_str(), interval(l["b"]).c_str(),
                    l["overlap"].is_null()     ? "-"
                    : l["overlap"].get<bool>() ? "yes"
                                               : "NO");
      s += buf;
    }
  }
  const std::string verdict = c["verdict"].get<std::string>();
  s += "\nverdict: ";
  s += verdict;
  s += "\n";
  return s;
}

}  // namespace grainflow
