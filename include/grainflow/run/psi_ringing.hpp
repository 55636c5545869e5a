#pragma once
// psi's ringing (issue 33, docs/model.md section 16): the damped rings in psi(t), found as peaks
// of its spectrum (measure/spectral_peak.hpp) and read by a fit in time (measure/ring_fit.hpp),
// with errors over its origin groups. At low I in large cells the cell's standing shear waves
// ring in psi (run/cell_ringing.hpp).
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grainflow/measure/autocorrelation.hpp"
#include "grainflow/measure/ring_fit.hpp"

namespace grainflow {

// a ring below this share of psi(0) is not reported: at I = 0.1 the spectrum's strongest local
// maxima held 1e-4 to 6e-4 (its noise), the cell's lowest shear wave at 4x10^4 grains 0.14 to 0.55
// (results/size-study/README.md)
inline constexpr double kRingingPeakWeight = 0.01;

// a ring is "significant" when its weight is this many of its errors above zero
inline constexpr double kSignificantRinging = 3.0;

// the spectrum's peaks of at least this area are the fit's candidates: half the weight reported,
// since the prominence's area is a rough share beside a decay (its base sits on the slope)
inline constexpr double kRingCandidateWeight = 0.005;
inline constexpr std::size_t kMaxRings = 3;

// a ring must last a third of its period (Q = pi tau / T >= 1): below that it is part of the decay
inline constexpr double kMinRingQuality = 1.0;

// the fit's window: this many of the longest candidate's periods, or psi's whole length if shorter
// (the rings measured die out within 2-3 periods; the weights moved by at most 0.02 between 6, 10
// and 15 periods and between decays of two and three exponentials, docs/model.md section 16)
inline constexpr double kRingFitPeriods = 10.0;

// the method's version, as records carry it (`method_version`): 2, the fit in time (2026-12-25).
// A record without it, or with another, was read otherwise (the spectral area alone, 2026-12-24),
// and its readers fit its curve again (run/cell_ringing.cpp)
inline constexpr int kRingingMethodVersion = 2;

// the method in words, as records carry it (`method`)
inline const std::string kRingingMethod =
    "damped rings fitted in time: c(t) = b1 e^{-t/s1} + b2 e^{-t/s2} + sum_r e^{-t/tau_r} (A_r cos w_r t + B_r sin "
    "w_r t) over 10 periods of the longest ring (or psi's length), Levenberg-Marquardt, from the peaks of psi's "
    "Hann-tapered cosine transform between 4 lags and half the longest lag (area at least 0.005, at most 3); a ring's "
    "weight is A_r, its share of psi(0); rings below 0.01, with Q = pi tau / T below 1, outside the periods searched "
    "or moved off their spectral peak (by more than twice its half width or two resolutions), the weakest first, "
    "then the weaker of two overlapping (frequencies closer than their summed half widths) are dropped and the "
    "rest fitted again (a fit that runs off drops its ring); errors by the delete-one-group jackknife over the "
    "origin groups, their overlap in time counted, each replicate fitted again from the whole's rings and read "
    "only where it stays within the whole ring's half width";

// psi's rings, the strongest first: the fit on psi's lags at spacing dt ("converged" false and no
// rings where psi has none)
RingFit psi_rings(const std::vector<double>& psi, double dt);

// {"found", "significant", "period", "period_stderr", "weight", "weight_stderr", "weight_n_eff",
//  "lifetime", "lifetime_stderr", "quality", "sine", "fit_to", "window_short", "rms",
//  "weight_all_peaks", "weight_all_peaks_stderr", "peaks", "method", "method_version"} of psi over its groups
// [first, end): the strongest ring, and the weights of all summed. Errors by the delete-one-group
// jackknife: every replicate and the whole cut to the shortest of their lags, each replicate
// fitted again from the whole's rings. "window_short": the fit's window holds fewer than 3 of the
// strongest ring's lifetimes, so its lifetime and the decay's trade off. "found": false where psi
// has no ring; the errors and "significant" are null where a replicate's fit fails or moves the
// strongest ring off the whole's (the sum's errors where it moves any ring).
nlohmann::json psi_ringing(const Autocorrelation& psi, std::size_t first_group, double dt);

}  // namespace grainflow
