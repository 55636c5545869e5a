#pragma once
// Local exponents of a power law y ~ I^n K^m: between each pair of neighbouring I at one K
// (and of neighbouring K at one I), n = Delta ln y / Delta ln I, with its 95% interval from the
// two points' standard errors. A global fit with a large chi^2 hides curvature; the local
// exponents show where, and over which range of I, a law holds (issue 16).
#include <nlohmann/json.hpp>
#include <vector>

namespace grainflow {

struct MeasuredPoint {
  double I, K, value, stderr_;  // one record's value of y and its standard error
};

// Records at the same (I, K) (several seeds) are first combined by their inverse-variance mean.
// Each entry: {"K" or "I": the fixed one, "from", "to", "exponent", "ci95_low", "ci95_high",
// "paper"}; points with a non-positive value or no error are left out. paper_I, paper_K: the
// paper's exponents (null where it gives none).
nlohmann::json local_exponents(const std::vector<MeasuredPoint>& points, const nlohmann::json& paper_I,
                               const nlohmann::json& paper_K);

}  // namespace grainflow
