#include "grainflow/fit/local_exponents.hpp"

#include <cmath>
#include <map>
#include <utility>

namespace grainflow {

namespace {

struct Combined {
  double value, stderr_;
};

// ln y and the error of ln y at each (I, K): the inverse-variance mean over its records
std::map<std::pair<double, double>, Combined> combine(const std::vector<MeasuredPoint>& points) {
  std::map<std::pair<double, double>, std::pair<double, double>> sums;  // sum w y, sum w
  for (const MeasuredPoint& p : points) {
    if (!(p.value > 0.0) || !(p.stderr_ > 0.0) || !std::isfinite(p.value)) continue;
    const double w = 1.0 / (p.stderr_ * p.stderr_);
    auto& s = sums[{p.I, p.K}];
    s.first += w * p.value;
    s.second += w;
  }
  std::map<std::pair<double, double>, Combined> out;
  for (const auto& [key, s] : sums) out[key] = {s.first / s.second, 1.0 / std::sqrt(s.second)};
  return out;
}

// the exponent between two points along one variable: d ln y / d ln x, error from both points
nlohmann::json exponent_between(double x0, const Combined& a, double x1, const Combined& b) {
  const double dlx = std::log(x1) - std::log(x0);
  const double n = (std::log(b.value) - std::log(a.value)) / dlx;
  const double e = std::hypot(a.stderr_ / a.value, b.stderr_ / b.value) / std::abs(dlx);
  return {{"from", x0}, {"to", x1}, {"exponent", n}, {"ci95_low", n - 1.96 * e}, {"ci95_high", n + 1.96 * e}};
}

}  // namespace

nlohmann::json local_exponents(const std::vector<MeasuredPoint>& points, const nlohmann::json& paper_I,
                               const nlohmann::json& paper_K) {
  const auto at = combine(points);
  // the map is ordered by (I, K): regroup by K for the I direction and by I for the K direction
  std::map<double, std::map<double, Combined>> by_K, by_I;
  for (const auto& [key, c] : at) {
    by_K[key.second][key.first] = c;
    by_I[key.first][key.second] = c;
  }
  // neighbours along each line of fixed `held` (K for the I direction, I for the K direction)
  auto along = [](const std::map<double, std::map<double, Combined>>& lines, const char* held,
                  const nlohmann::json& paper) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& [fixed, line] : lines)
      for (auto it = line.begin(); it != line.end() && std::next(it) != line.end(); ++it) {
        nlohmann::json e = exponent_between(it->first, it->second, std::next(it)->first, std::next(it)->second);
        e[held] = fixed;
        e["paper"] = paper;
        out.push_back(std::move(e));
      }
    return out;
  };
  return {{"along_I", along(by_K, "K", paper_I)}, {"along_K", along(by_I, "I", paper_K)}};
}

}  // namespace grainflow
