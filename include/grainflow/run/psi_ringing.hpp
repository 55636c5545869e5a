#pragma once
// psi's ringing (issue 33, docs/model.md section 16): the peaks of psi's spectrum
// (measure/spectral_peak.hpp), with errors over its origin groups. At low I in large cells the
// cell's standing shear waves ring in psi (run/cell_ringing.hpp).
#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

#include "grainflow/measure/autocorrelation.hpp"
#include "grainflow/measure/spectral_peak.hpp"

namespace grainflow {

// a spectral peak of psi below this share of psi(0) is not reported: at I = 0.1 the strongest
// local maxima held 1e-4 to 6e-4 (the spectrum's noise), the cell's lowest shear wave at
// 4x10^4 grains 0.17 to 0.62 (results/size-study/README.md)
inline constexpr double kRingingPeakWeight = 0.01;

// a peak is "significant" when its weight is this many of its errors above zero
inline constexpr double kSignificantRinging = 3.0;

// psi's oscillations of weight at least kRingingPeakWeight, the strongest first, with periods
// from 4 lags (resolved) to half the longest lag (two periods inside the data)
std::vector<SpectralPeak> psi_oscillations(const std::vector<double>& psi, double dt);

// {"found", "significant", "period", "period_stderr", "weight", "weight_stderr", "weight_n_eff",
//  "band", "band_clipped", "weight_all_peaks", "weight_all_peaks_stderr", "peaks", "method"} of
// psi over its groups [first, end): the strongest peak, and the weights of all summed. Errors by
// the delete-one-group jackknife: every replicate and the whole cut to the shortest of their
// lags (a replicate without the one group that reached the longest lags is shorter, and its
// taper would differ), each replicate reading every peak again inside the whole's band
// (oscillation_near). "found": false where psi has none; the errors and "significant" are null
// where a replicate lacks the strongest peak.
nlohmann::json psi_ringing(const Autocorrelation& psi, std::size_t first_group, double dt);

}  // namespace grainflow
