#pragma once
// Two results databases of one grid against each other (`grainflow db compare A B`, and the end
// of `grainflow reproduce` against the committed reference). For every state point (I, K) both
// hold completed, and each observable, z = (b - a) / hypot(stderr_a, stderr_b); per observable
// the rms and largest |z| (an rms of about 1 when the error bars are right and nothing moved;
// it "differs" beyond the rms that n right z's exceed with probability rms_false_alarm, or a
// fixed rms_limit: docs/error-bars.md section 8 measured the false alarms of each);
// the paper's laws fitted to each, parameter by parameter, with whether their 95% intervals
// overlap; and a verdict. Several seeds of one point are averaged first (their standard errors
// combined as for a mean). No physics here: it reads database JSON.
#include <nlohmann/json.hpp>
#include <string>

namespace grainflow {

struct CompareOptions {
  double z_limit = 5.0;  // a point's observable "differs" beyond this |z|
  // an observable "differs" when its rms z over its n points exceeds rms_limit if that is set
  // (> 0), else rms_error_scale times the rms that n right z's exceed with probability
  // rms_false_alarm: errors are right to about 25% (docs/error-bars.md: pooled ratios 0.8-1.25),
  // so 1.25 x (3.29 at n = 1, 2.15 at 4, 1.43 at 28). On the calibration's seed pairs this calls
  // 0.1-0.2% of comparisons of one model different at 1 to 28 points; a fixed 2 called 25% at 1
  // point and 9% at 4 (docs/error-bars.md section 8)
  double rms_limit = 0.0;
  double rms_false_alarm = 1e-3;
  double rms_error_scale = 1.25;
  int bootstrap = 0;       // resamples of each fit (0: covariance intervals only)
};

// {"schema": "grainflow.compare/1", "points": {"common", "only_a", "only_b"}, "settings_differ": [...],
//  "observables": {name: {"rms_z", "max_abs_z", "at": {I, K}, "n"}}, "beyond": [{I, K, observable, z, a, b}],
//  "laws": [{law, parameter, a: {value, ci95_low, ci95_high}, b: {...}, overlap}], "agree": bool,
//  "verdict": "..."}
nlohmann::json compare_databases(const nlohmann::json& a, const nlohmann::json& b, const CompareOptions& options = {});

// the comparison as text for the terminal, names_a / names_b the two databases' paths
std::string compare_report(const nlohmann::json& comparison, const std::string& name_a, const std::string& name_b);

}  // namespace grainflow
