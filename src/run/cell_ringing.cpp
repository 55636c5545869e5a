#include "grainflow/run/cell_ringing.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/run/persistence.hpp"

namespace grainflow {

double affine_shear_wave_speed(double contacts_per_grain, double kn, double kt, double rho) {
  // c_t^2 = G / (rho phi), G = Z phi (k_n + k_t) / (4 pi): the derivation in the header
  return std::sqrt(contacts_per_grain * (kn + kt) / (4.0 * std::numbers::pi * rho));
}

namespace {
double number_at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* at = &j;
  for (const char* key : path) {
    if (!at->is_object() || !at->contains(key)) return NAN;
    at = &(*at)[key];
  }
  return at->is_number() ? at->get<double>() : NAN;
}
}  // namespace

nlohmann::json cell_ringing(const nlohmann::json& result, double lx) {
  nlohmann::json peak;
  std::string from = "psi.ringing";
  if (result.contains("psi") && result["psi"].contains("ringing")) {
    peak = result["psi"]["ringing"];
  } else if (result.contains("psi") && result["psi"].contains("psi")) {
    const std::vector<SpectralPeak> peaks =
        psi_oscillations(result["psi"]["psi"].get<std::vector<double>>(), result["psi"]["dt"].get<double>());
    double weight_all = 0.0;
    for (const SpectralPeak& p : peaks) weight_all += p.weight;
    peak = peaks.empty() ? nlohmann::json{{"found", false}}
                         : nlohmann::json{{"found", true},
                                          {"period", peaks.front().period},
                                          {"weight", peaks.front().weight},
                                          {"weight_all_peaks", weight_all}};
    from = "psi curve";
  } else {
    return {{"found", false}, {"from", "no psi"}};
  }
  if (!peak.value("found", false)) return {{"found", false}, {"from", from}};
  const double z = number_at(result, {"observables", "Z", "value"});
  const double c_t = affine_shear_wave_speed(z, number_at(result, {"derived", "kn"}), number_at(result, {"derived", "kt"}),
                                             number_at(result, {"derived", "rho"}));
  const double period = peak["period"].get<double>(), affine = lx / c_t;
  return {{"found", true},
          {"significant", peak.value("significant", nlohmann::json(nullptr))},
          {"period", period},
          {"period_stderr", peak.value("period_stderr", nlohmann::json(nullptr))},
          {"weight", peak["weight"]},
          {"weight_stderr", peak.value("weight_stderr", nlohmann::json(nullptr))},
          {"weight_all_peaks", peak.value("weight_all_peaks", nlohmann::json(nullptr))},
          {"weight_all_peaks_stderr", peak.value("weight_all_peaks_stderr", nlohmann::json(nullptr))},
          {"affine_shear_speed", or_null(c_t)},
          {"affine_shear_period", or_null(affine)},
          {"period_over_affine", or_null(period / affine)},
          {"from", from}};
}

nlohmann::json record_cell_ringing(const nlohmann::json& result) {
  if (result.contains("cell_ringing")) return result["cell_ringing"];
  const double lx = result.contains("velocity_field") && result["velocity_field"].contains("grid")
                        ? result["velocity_field"]["grid"][0].get<double>() * result["velocity_field"]["cell"][0].get<double>()
                        : NAN;
  return cell_ringing(result, lx);
}

}  // namespace grainflow
