#include "grainflow/sweep/record_parts.hpp"

#include <cstdint>
#include <cstdio>

namespace grainflow {

StoredRecord split_record(const nlohmann::json& entry) {
  StoredRecord s;
  s.summary = entry;
  s.fit_digest = fit_digest_of(entry);
  if (!s.summary.contains("result") || !s.summary["result"].is_object()) return s;
  nlohmann::json& result = s.summary["result"];
  for (const char* part : kHeavyParts)
    if (auto it = result.find(part); it != result.end()) {
      s.parts.emplace_back(part, std::move(*it));
      result.erase(it);
    }
  return s;
}

nlohmann::json join_record(nlohmann::json summary, const std::vector<std::pair<std::string, nlohmann::json>>& parts) {
  for (const auto& [name, content] : parts) summary["result"][name] = content;
  return summary;
}

nlohmann::json summary_of(const nlohmann::json& entry) {
  if (!entry.contains("result") || !entry["result"].is_object()) return entry;
  nlohmann::json s = entry;
  for (const char* part : kHeavyParts) s["result"].erase(part);
  return s;
}

nlohmann::json fit_digest_of(const nlohmann::json& entry) {
  if (!entry.contains("result") || !entry["result"].is_object()) return nullptr;
  const nlohmann::json& result = entry["result"];
  nlohmann::json d = nlohmann::json::object();
  if (result.contains("pdfs"))
    for (const char* name : {"abs_fy", "vy"}) {
      if (!result["pdfs"].contains(name) || !result["pdfs"][name].contains("linear")) continue;
      const nlohmann::json& pdf = result["pdfs"][name]["linear"];
      const auto &e = pdf["edges"], &p = pdf["density"], &c = pdf["counts"];
      nlohmann::json x = nlohmann::json::array(), density = nlohmann::json::array();
      for (std::size_t b = 0; b < p.size(); ++b) {
        if (c[b].get<double>() < 10.0) continue;
        x.push_back(0.5 * (e[b].get<double>() + e[b + 1].get<double>()));
        density.push_back(p[b]);
      }
      d[name] = {{"x", std::move(x)}, {"density", std::move(density)}};
    }
  if (result.contains("velocity_profile")) {
    const nlohmann::json& v = result["velocity_profile"];
    for (const char* k : {"slope_over_gd", "max_deviation_over_gd_ly"})
      if (v.contains(k)) d["velocity_profile"][k] = v[k];
  }
  return d;
}

bool kept_in_fit_view(const std::vector<std::string>& where, const std::string& key) {
  auto one_of = [&](std::initializer_list<const char*> keys) {
    for (const char* k : keys)
      if (key == k) return true;
    return false;
  };
  if (where.empty()) return one_of({"status", "parameters", "error", "result", "key", "fit_digest"});
  if (where.size() == 1 && where[0] == "result") return one_of({"observables", "steady_state", "homogeneity", "finite_size"});
  if (where.size() == 3 && where[0] == "result" && where[1] == "observables") return one_of({"value", "stderr"});
  return true;
}

namespace {
nlohmann::json filtered(const nlohmann::json& j, std::vector<std::string>& where) {
  if (!j.is_object()) return j;
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [k, v] : j.items())
    if (kept_in_fit_view(where, k)) {
      where.push_back(k);
      out[k] = filtered(v, where);
      where.pop_back();
    }
  return out;
}
}  // namespace

nlohmann::json fit_view_of(const nlohmann::json& entry, nlohmann::json fit_digest) {
  std::vector<std::string> where;
  nlohmann::json v = filtered(entry, where);
  if (!fit_digest.is_null()) v["fit_digest"] = std::move(fit_digest);
  return v;
}

std::string key_hash(const std::string& key) {
  // FNV-1a's multiply, from 1469598103934665603 (not FNV's offset basis, one digit short): kept,
  // since the checkpoints committed with a grid are named by it
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ULL;
  char name[32];
  std::snprintf(name, sizeof name, "%016llx", static_cast<unsigned long long>(h));
  return name;
}

}  // namespace grainflow
