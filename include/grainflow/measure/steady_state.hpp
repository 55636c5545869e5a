#pragma once
// Where does the steady state begin? MSER (White 1997, Simulation 69, 323): the truncation d
// that minimises the squared standard error of the remaining mean, sum_{k>=d}(x_k - m_d)^2 /
// (n - d)^2, searched over the first half of the series. Measured on the run itself.
#include <cstddef>
#include <vector>

namespace grainflow {

std::size_t mser_truncation(const std::vector<double>& series);

// Is the retained window [start, end) stationary? The means of its two halves compared with
// their standard errors (mean_error.hpp), z = |m2 - m1| / sqrt(se1^2 + se2^2). MSER always returns a
// window; a flow with no steady state (no dissipation, say) shows here as z far above 1.
struct HalfComparison {
  double first = 0.0, second = 0.0;  // means of the two halves
  double z = 0.0;                    // their difference in combined standard errors
};
HalfComparison compare_halves(const std::vector<double>& series, std::size_t start);

// The z above which the halves count as drifting: the 704 series of the 176 stationary
// calibration runs give z <= 3.37 and no alarm (docs/error-bars.md), a sheared elastic
// frictionless gas z = 9 (docs/robustness.md).
inline constexpr double kDriftZ = 4.0;

}  // namespace grainflow
