#include "grainflow/run/cell_ringing.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/run/psi_ringing.hpp"

namespace grainflow {

double affine_shear_wave_speed(double contacts_per_grain, double kn, double kt, double rho) {
  // c_t^2 = G / (rho phi), G = Z phi (k_n + k_t) / (4 pi): the derivation in the header
  return std::sqrt(contacts_per_grain * (kn + kt) / (4.0 * std::numbers::pi * rho));
}

namespace {
// a stored curve up to its first entry that is not a number (a NaN is written as null)
std::vector<double> curve(const nlohmann::json& j) {
  std::vector<double> out;
  if (!j.is_array()) return out;
  for (const auto& v : j) {
    if (!v.is_number()) break;
    out.push_back(v.get<double>());
  }
  return out;
}

// the ring an older record's psi curve holds, as psi_ringing would report it without errors (from
// the stored curve: psi_ringing fitted it cut to the lags every replicate reaches, which may be
// fewer)
nlohmann::json ring_from_curve(const nlohmann::json& psi) {
  const double dt = number_at(psi, {"dt"});
  const RingFit fit = std::isfinite(dt) && psi.contains("psi") ? psi_rings(curve(psi["psi"]), dt) : RingFit{};
  if (fit.rings.empty()) return {{"found", false}};
  const Ring& r = fit.rings.front();
  return {{"found", true},
          {"period", r.period},
          {"weight", r.weight},
          {"lifetime", r.lifetime},
          {"quality", r.quality()},
          {"window_short", fit.window_short(dt)},
          {"weight_all_peaks", fit.summed_weight()}};
}

// the record's own reading, where it is the fit's (older records read the spectrum's area)
bool own_fit(const nlohmann::json& block) {
  return block.is_object() && block.value("method_version", 0) == kRingingMethodVersion;
}
}  // namespace

nlohmann::json cell_ringing(const nlohmann::json& result, double lx) {
  if (!result.contains("psi") || !result["psi"].is_object()) return {{"found", false}, {"from", "no psi"}};
  const bool own = result["psi"].contains("ringing") && own_fit(result["psi"]["ringing"]);
  const std::string from = own ? "psi.ringing" : "psi curve";
  const nlohmann::json peak = own ? result["psi"]["ringing"] : ring_from_curve(result["psi"]);
  if (!peak.value("found", false))
    return {{"found", false}, {"from", from}, {"method", kRingingMethod}, {"method_version", kRingingMethodVersion}};
  const double c_t =
      affine_shear_wave_speed(number_at(result, {"observables", "Z", "value"}), number_at(result, {"derived", "kn"}),
                              number_at(result, {"derived", "kt"}), number_at(result, {"derived", "rho"}));
  const double period = number_at(peak, {"period"}), affine = lx / c_t;
  auto field = [&](const char* key) { return peak.contains(key) ? peak[key] : nlohmann::json(nullptr); };
  return {{"found", true},
          {"significant", field("significant")},
          {"period", or_null(period)},
          {"period_stderr", field("period_stderr")},
          {"weight", field("weight")},
          {"weight_stderr", field("weight_stderr")},
          {"weight_all_peaks", field("weight_all_peaks")},
          {"weight_all_peaks_stderr", field("weight_all_peaks_stderr")},
          {"lifetime", field("lifetime")},
          {"lifetime_stderr", field("lifetime_stderr")},
          {"quality", field("quality")},
          {"window_short", field("window_short")},
          {"affine_shear_speed", or_null(c_t)},
          {"affine_shear_period", or_null(affine)},
          {"period_over_affine", or_null(period / affine)},
          {"from", from},
          {"method", kRingingMethod},
          {"method_version", kRingingMethodVersion}};
}

nlohmann::json record_cell_ringing(const nlohmann::json& result) {
  if (result.contains("cell_ringing") && own_fit(result["cell_ringing"])) return result["cell_ringing"];
  // the cell's length from the velocity field's grid and cell, where that heavy part is loaded
  double lx = NAN;
  if (result.contains("velocity_field") && result["velocity_field"].is_object()) {
    const nlohmann::json& f = result["velocity_field"];
    const std::vector<double> grid = curve(f.value("grid", nlohmann::json())),
                              cell = curve(f.value("cell", nlohmann::json()));
    if (!grid.empty() && !cell.empty()) lx = grid[0] * cell[0];
  }
  return cell_ringing(result, lx);
}

}  // namespace grainflow
