#include "grainflow/run/observable_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace grainflow {

nlohmann::json error_json(const MeanError& e) {
  return {{"value", e.mean},
          {"stderr", e.stderr_},
          {"n_eff", e.n_effective},
          {"tau_int_samples", e.tau_int},
          {"reliable", e.reliable}};
}

nlohmann::json estimate(const std::vector<double>& series, std::size_t first, double scale) {
  const auto begin = series.begin() + static_cast<std::ptrdiff_t>(std::min(first, series.size()));
  if (first >= series.size() || std::any_of(begin, series.end(), [](double x) { return std::isnan(x); }))
    return {{"value", nullptr}, {"stderr", nullptr}, {"n_eff", 0}, {"tau_int_samples", nullptr}, {"reliable", false}};
  std::vector<double> v(begin, series.end());
  for (double& x : v) x *= scale;
  return error_json(mean_error(v));
}

double relative_error(const nlohmann::json& e) {
  if (e["value"].is_null() || e["stderr"].is_null()) return std::numeric_limits<double>::infinity();
  const double v = e["value"].get<double>(), s = e["stderr"].get<double>();
  return v != 0.0 ? std::abs(s / v) : std::numeric_limits<double>::infinity();
}

nlohmann::json or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double number_at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* at = &j;
  for (const char* key : path) {
    if (!at->is_object() || !at->contains(key)) return NAN;
    at = &(*at)[key];
  }
  return at->is_number() ? at->get<double>() : NAN;
}

nlohmann::json pdf_json(const Pdf& p) { return {{"edges", p.edges}, {"density", p.density}, {"counts", p.counts}}; }

std::vector<double> series_or_untaken(const nlohmann::json& series, const char* key, std::size_t samples) {
  return series.contains(key) ? series.at(key).get<std::vector<double>>() : std::vector<double>(samples, std::nan(""));
}

}  // namespace grainflow
