#include "grainflow/run/finite_size.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "grainflow/run/observable_estimate.hpp"

namespace grainflow {


nlohmann::json finite_size_verdict(const nlohmann::json& observables, double lx, double ly) {
  const double share = number_at(observables, {"long_wave_share", "value"}),
               share_se = number_at(observables, {"long_wave_share", "stderr"});
  const double slope = number_at(observables, {"long_wave_slope", "value"}),
               slope_se = number_at(observables, {"long_wave_slope", "stderr"});
  const double ell = number_at(observables, {"vortex_size", "value"}),
               zero = number_at(observables, {"C_yy_first_zero", "value"});
  const bool bound = observables.contains("vortex_size") && observables["vortex_size"].contains("bound");
  // the slope, where the record has one, can only make a cell smaller: a spectrum still rising
  // towards the cell's size is cut off by it, whatever share its first shell holds
  const bool slope_too_small = std::isfinite(slope) && slope <= kLongWaveSlopeTooSmall;
  const char* verdict = !std::isfinite(share)                                    ? "not_measured"
                        : share >= kLongWaveShareTooSmall || slope_too_small    ? "too_small"
                        : share <= kLongWaveShareLargeEnough                    ? "large_enough"
                                                                                : "undecided";
  return {{"verdict", verdict},
          {"long_wave_share", or_null(share)},
          {"long_wave_share_stderr", or_null(share_se)},
          {"long_wave_slope", or_null(slope)},
          {"long_wave_slope_stderr", or_null(slope_se)},
          {"ell_over_Lx", or_null(ell / lx)},
          {"ell_over_Ly", or_null(ell / ly)},
          {"ell_is_bound", bound},
          {"C_yy_zero_over_Lx", or_null(zero / lx)},
          {"thresholds",
           {{"large_enough_at_most", kLongWaveShareLargeEnough},
            {"too_small_from", kLongWaveShareTooSmall},
            {"slope_too_small_at_most", kLongWaveSlopeTooSmall}}},
          {"rule",
           "the long-wave share (shell 1 of E(k) over all shells but k = 0): large enough at most the largest share "
           "measured in a converged cell, too small from the smallest measured in one whose dv and F still grew "
           "with it, undecided between; too small also where E(k)'s slope over shells 1-4 is at most "
           "slope_too_small_at_most (the spectrum still rising towards the cell's size) (docs/model.md section 16)"}};
}

nlohmann::json record_finite_size(const nlohmann::json& result) {
  if (result.contains("finite_size")) return result["finite_size"];
  const nlohmann::json none = nlohmann::json::object();
  const nlohmann::json& o = result.contains("observables") ? result["observables"] : none;
  // the cell's size from the field's grid and cell, where that heavy part is loaded
  double lx = NAN, ly = NAN;
  if (result.contains("velocity_field") && result["velocity_field"].contains("grid")) {
    const nlohmann::json& f = result["velocity_field"];
    lx = f["grid"][0].get<double>() * f["cell"][0].get<double>();
    ly = f["grid"][1].get<double>() * f["cell"][1].get<double>();
  }
  nlohmann::json v = finite_size_verdict(o, lx, ly);
  if (v["verdict"] != "not_measured") v["read_from_share"] = true;
  return v;
}

std::string finite_size_label(const nlohmann::json& result) {
  const nlohmann::json f = record_finite_size(result);
  return f.value("verdict", "?") + (f.value("read_from_share", false) ? "(share)" : "");
}

std::string too_small_reason(const nlohmann::json& result) {
  const nlohmann::json f = record_finite_size(result);
  if (f.value("verdict", "") != "too_small") return "";
  char buf[240];
  const double share = f["long_wave_share"].get<double>();
  if (share >= kLongWaveShareTooSmall)
    std::snprintf(buf, sizeof buf,
                  "cell too small: the longest wavelengths hold %.2f of the fluctuation energy (from %.2f on, dv and "
                  "F still grew with the cell)",
                  share, kLongWaveShareTooSmall);
  else
    std::snprintf(buf, sizeof buf,
                  "cell too small: E(k) still rises towards the cell's size, as k^%.2f over its longest wavelengths "
                  "(from k^%.1f on, dv and F still grew with the cell)",
                  f["long_wave_slope"].get<double>(), kLongWaveSlopeTooSmall);
  return buf;
}

}  // namespace grainflow
