#pragma once
// Is the cell big enough? (issue 33, docs/model.md section 16, "The finite-size verdict"): the
// share of the fluctuation energy in the longest wavelengths the cell holds, against thresholds
// that the size study measured, with the vortex size and C_yy's first zero over the cell beside.
#include <nlohmann/json.hpp>

namespace grainflow {

// The largest long-wave share measured in a cell whose dv, F, A and Psi did not change with the
// cell: (0.1, 1e-3) at N = 10^4 held 0.065 and 0.074 (+- 0.006), the same within errors at 4x10^4
// grains (results/size-study/README.md); rounded up by that error.
inline constexpr double kLongWaveShareLargeEnough = 0.08;
// The smallest long-wave share measured in a cell whose observables still grew with it:
// (0.01, 1e-3) at N = 10^4 held 0.288 and 0.295 (+- 0.013, 0.016) while from 10^4 to 4x10^4
// grains F rose from 1.270 to 1.416 and dv from 3.44 to 3.76 (docs/reproduction.md); less two
// of its errors.
inline constexpr double kLongWaveShareTooSmall = 0.26;
// The spectrum's slope over the cell's four longest wavelengths (long_wave_slope): every cell
// whose observables still moved with it held -0.96 to -2.23 (I <= 0.01, N = 10^4 to 1.6x10^5),
// every converged one -0.03 to +0.43 (I = 0.1, N = 10^4 and 4x10^4): results/size-study/README.md.
// At -1 or below the energy in the wavelengths the cell cuts off grows at least as ln L; the
// threshold sits between the two measured ranges.
inline constexpr double kLongWaveSlopeTooSmall = -0.5;

// {"verdict": "large_enough" | "undecided" | "too_small" | "not_measured", "long_wave_share",
//  "long_wave_share_stderr", "long_wave_slope", "long_wave_slope_stderr", "ell_over_Lx",
//  "ell_over_Ly", "ell_is_bound", "C_yy_zero_over_Lx", "thresholds", "rule"} from a record's
// observables (velocity_field's readings) and the cell's size. Too small when the share is at
// least kLongWaveShareTooSmall or the spectrum's slope at most kLongWaveSlopeTooSmall; large
// enough when the share is at most kLongWaveShareLargeEnough and the slope, where the record has
// one (records written before it was added have none), is above it; "undecided" between: no cell
// measured there yet.
nlohmann::json finite_size_verdict(const nlohmann::json& observables, double lx, double ly);

// A record's verdict: its own `finite_size` block, or, for a record written after the velocity
// field part but before the verdict (2026-12-21), the same verdict read from its long-wave share,
// marked `read_from_share` (the lengths over the cell are there only if its velocity_field part
// is loaded); "not_measured" for a record from before the field part
nlohmann::json record_finite_size(const nlohmann::json& result);

// the verdict as `db list` shows it, with "(share)" appended where it was read from the
// long-wave share of a record without its own block (record_finite_size): "too_small(share)"
std::string finite_size_label(const nlohmann::json& result);

// the one-line reason a record's cell is too small for the laws, or "" (any other verdict, or
// a record without a long-wave share)
std::string too_small_reason(const nlohmann::json& result);

}  // namespace grainflow
