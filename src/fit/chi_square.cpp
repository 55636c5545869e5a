#include "grainflow/fit/chi_square.hpp"

#include <cmath>
#include <stdexcept>

namespace grainflow {

namespace {
// Q(a, x) = Gamma(a, x) / Gamma(a): the power series of P = 1 - Q below x = a + 1, the
// continued fraction of Q (modified Lentz) above, as in Press et al., Numerical Recipes, 6.2
double upper_regularised_gamma(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int k = 1; k < 10000 && std::abs(term) > 1e-16 * std::abs(sum); ++k) {
      term *= x / (a + k);
      sum += term;
    }
    return 1.0 - sum * std::exp(log_prefactor);
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int k = 1; k < 10000; ++k) {
    const double an = -k * (k - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < 1e-16) break;
  }
  return h * std::exp(log_prefactor);
}
}  // namespace

double chi_square_survival(double x, int n) {
  if (n < 1) throw std::invalid_argument("chi_square_survival: n must be >= 1");
  return upper_regularised_gamma(0.5 * n, 0.5 * x);
}

double chi_square_inverse_survival(double alpha, int n) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("chi_square_inverse_survival: alpha in (0, 1)");
  // the survival falls monotonically in x: bracket, then bisect (to 1e-12 relative)
  double lo = 0.0, hi = n + 10.0 * std::sqrt(2.0 * n) + 10.0;
  while (chi_square_survival(hi, n) > alpha) hi *= 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_survival(mid, n) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double rms_z_bound(double alpha, int n) { return std::sqrt(chi_square_inverse_survival(alpha, n) / n); }

}  // namespace grainflow
