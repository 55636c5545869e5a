#include "grainflow/measure/ring_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace grainflow {

namespace {

// x = [b_1, ln s_1, b_2, ln s_2, then per ring A, B, ln tau, omega]: the logarithms keep the
// times positive without bounds
constexpr Eigen::Index kDecay = 4, kPerRing = 4;

Eigen::Index rings_in(const Eigen::VectorXd& x) { return (x.size() - kDecay) / kPerRing; }

// r = model - c over the lags, and its Jacobian when asked
double residuals(const std::vector<double>& c, double dt, Eigen::Index lags, const Eigen::VectorXd& x,
                 Eigen::VectorXd& r, Eigen::MatrixXd* jacobian) {
  const Eigen::Index rings = rings_in(x);
  r.resize(lags);
  if (jacobian) jacobian->resize(lags, x.size());
  const double s1 = std::exp(x[1]), s2 = std::exp(x[3]);
  for (Eigen::Index k = 0; k < lags; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double e1 = std::exp(-t / s1), e2 = std::exp(-t / s2);
    double model = x[0] * e1 + x[2] * e2;
    if (jacobian) {
      auto row = jacobian->row(k);
      row[0] = e1, row[1] = x[0] * e1 * t / s1, row[2] = e2, row[3] = x[2] * e2 * t / s2;
    }
    for (Eigen::Index q = 0; q < rings; ++q) {
      const Eigen::Index o = kDecay + kPerRing * q;
      const double a = x[o], b = x[o + 1], tau = std::exp(x[o + 2]), omega = x[o + 3];
      const double e = std::exp(-t / tau), co = std::cos(omega * t), si = std::sin(omega * t);
      const double ring = e * (a * co + b * si);
      model += ring;
      if (jacobian) {
        auto row = jacobian->row(k);
        row[o] = e * co, row[o + 1] = e * si, row[o + 2] = ring * t / tau, row[o + 3] = e * t * (b * co - a * si);
      }
    }
    r[k] = model - c[static_cast<std::size_t>(k)];
  }
  return r.squaredNorm();
}

// the times' logarithms are held inside [ln(dt / 10), ln(100 window)]: outside, a ring or decay
// has left the data (t / tau overflows in the Jacobian below, or a decay is a constant)
struct TimeBounds {
  double lo, hi;
  TimeBounds(double dt, Eigen::Index lags) : lo(std::log(dt / 10.0)), hi(std::log(100.0 * dt * static_cast<double>(lags))) {}
  static bool is_time(const Eigen::VectorXd& x, Eigen::Index k) {
    return k == 1 || k == 3 || (k >= kDecay && (k - kDecay) % kPerRing == 2 && k < x.size());
  }
  void clamp(Eigen::VectorXd& x) const {
    for (Eigen::Index k = 0; k < x.size(); ++k)
      if (is_time(x, k)) x[k] = std::clamp(x[k], lo, hi);
  }
  // a time at its bound whose descent direction -g points out: held there (its row of the step
  // zero), and left out of the stationarity test, as a bounded least squares' active set
  bool held(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::Index k) const {
    return is_time(x, k) && ((x[k] >= hi && g[k] < 0.0) || (x[k] <= lo && g[k] > 0.0));
  }
};

// Levenberg-Marquardt (Marquardt, J. SIAM 11, 431, 1963): (J^T J + lambda D) delta = -J^T r with D
// the running maximum of diag(J^T J) (More, Lecture Notes in Math. 630, 105, 1978), lambda / 3 on
// a step taken and x 4 on one refused. Done at a stationary point, where the residual is
// orthogonal to every column of J to within a cosine of 1e-9 (MINPACK's gtol), or when a step
// taken at lambda <= 1 (near Gauss-Newton), or five taken in a row at any lambda, lower the cost by
// at most 1e-9 of it (MINPACK's default ftol is 1.5e-8) or move x by at most 1e-8 of it, or when
// no step lowers it even at lambda = 1e12 (a minimum to rounding); not converged at the iteration
// cap. (One tiny step at a large lambda is not the end: in a valley where a ring's lifetime trades
// off against the decay such steps can still make way. Five are. Where psi's decay is one
// exponential, the fit's two form a valley LM only crawls along, 1e-9 of the cost a step over
// 1000 steps with the cosine at 1e-5 to 5e-3, and the ring's weight moved in its 4th digit.)
// Returns whether it converged; cost is the least squared residual reached.
bool minimise(const std::vector<double>& c, double dt, Eigen::Index lags, Eigen::VectorXd& x, double& cost) {
  Eigen::VectorXd r, r_try;
  Eigen::MatrixXd j;
  const TimeBounds bounds(dt, lags);
  bounds.clamp(x);
  cost = residuals(c, dt, lags, x, r, &j);
  Eigen::VectorXd scale = Eigen::VectorXd::Constant(x.size(), 1e-12);
  double lambda = 1e-3;
  int small_in_a_row = 0;
  for (int it = 0; it < 1000; ++it) {
    if (!std::isfinite(cost) || !j.allFinite()) return false;
    Eigen::MatrixXd jtj = j.transpose() * j;
    Eigen::VectorXd g = j.transpose() * r;
    for (Eigen::Index k = 0; k < g.size(); ++k)
      if (bounds.held(x, g, k)) jtj.row(k).setZero(), jtj.col(k).setZero(), jtj(k, k) = 1.0, g[k] = 0.0;
    const double r_norm = r.norm();
    double cosine = 0.0;
    for (Eigen::Index k = 0; k < g.size(); ++k)
      if (jtj(k, k) > 0.0) cosine = std::max(cosine, std::abs(g[k]) / (std::sqrt(jtj(k, k)) * r_norm));
    if (!(r_norm > 0.0) || cosine <= 1e-9) return true;
    scale = scale.cwiseMax(jtj.diagonal());
    bool stepped = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * scale;
      Eigen::VectorXd x_try = x + a.ldlt().solve(-g);
      bounds.clamp(x_try);
      const double cost_try = residuals(c, dt, lags, x_try, r_try, nullptr);
      if (std::isfinite(cost_try) && cost_try < cost) {
        const bool small = cost - cost_try <= 1e-9 * cost || (x_try - x).norm() <= 1e-8 * (x.norm() + 1e-8);
        small_in_a_row = small ? small_in_a_row + 1 : 0;
        const bool done = small && (lambda <= 1.0 || small_in_a_row >= 5);
        x = x_try, lambda = std::max(lambda / 3.0, 1e-12);
        cost = residuals(c, dt, lags, x, r, &j);
        if (done) return std::isfinite(cost);
        stepped = true;
        break;
      }
      lambda *= 4.0;
    }
    if (!stepped) return true;  // no step lowers the cost: a minimum to rounding
  }
  return false;
}

// the amplitudes b_1, b_2, A_r, B_r that fit best with the times and frequencies of x held
void linear_amplitudes(const std::vector<double>& c, double dt, Eigen::Index lags, Eigen::VectorXd& x) {
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  Eigen::VectorXd zeroed = x;
  zeroed[0] = zeroed[2] = 0.0;
  for (Eigen::Index q = 0; q < rings_in(x); ++q) {
    const Eigen::Index o = kDecay + kPerRing * q;
    zeroed[o] = zeroed[o + 1] = 0.0;
  }
  residuals(c, dt, lags, zeroed, r, &j);  // r = -c; the amplitude columns do not depend on the amplitudes
  std::vector<Eigen::Index> columns = {0, 2};
  for (Eigen::Index q = 0; q < rings_in(x); ++q) {
    const Eigen::Index o = kDecay + kPerRing * q;
    columns.push_back(o), columns.push_back(o + 1);
  }
  Eigen::MatrixXd design(lags, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t i = 0; i < columns.size(); ++i) design.col(static_cast<Eigen::Index>(i)) = j.col(columns[i]);
  const Eigen::VectorXd amplitudes = design.colPivHouseholderQr().solve(-r);
  for (std::size_t i = 0; i < columns.size(); ++i) x[columns[i]] = amplitudes[static_cast<Eigen::Index>(i)];
}

RingFit unpack(const Eigen::VectorXd& x, double cost, Eigen::Index lags, bool minimum) {
  RingFit f;
  f.decay = {x[0], std::exp(x[1]), x[2], std::exp(x[3])};
  f.lags = static_cast<std::size_t>(lags);
  f.rms = std::sqrt(cost / static_cast<double>(lags));
  f.converged = minimum && std::isfinite(cost) && x.allFinite();
  for (Eigen::Index q = 0; q < rings_in(x); ++q) {
    const Eigen::Index o = kDecay + kPerRing * q;
    Ring g;
    g.weight = x[o], g.lifetime = std::exp(x[o + 2]);
    // (omega, B) and (-omega, -B) are the same ring: a fit that crossed omega = 0 is read folded
    const double omega = std::abs(x[o + 3]);
    g.sine = x[o + 3] < 0.0 ? -x[o + 1] : x[o + 1];
    g.period = omega > 0.0 ? 2.0 * std::numbers::pi / omega : 0.0;
    f.converged = f.converged && g.lifetime > 0.0 && g.period > 0.0 && std::isfinite(g.period);
    f.rings.push_back(g);
  }
  return f;
}

Eigen::Index lags_to(const std::vector<double>& c, double dt, double fit_to) {
  const double last = std::floor(fit_to / dt + 1e-9);
  return std::min(static_cast<Eigen::Index>(c.size()), static_cast<Eigen::Index>(std::max(0.0, last)) + 1);
}

}  // namespace

RingFit fit_rings(const std::vector<double>& c, double dt, const std::vector<Ring>& guesses, double fit_to) {
  const Eigen::Index rings = static_cast<Eigen::Index>(guesses.size());
  const Eigen::Index lags = lags_to(c, dt, fit_to);
  if (!(dt > 0.0) || lags < kDecay + kPerRing * rings + 4) return {};
  double longest = dt;
  for (const Ring& g : guesses) longest = std::max(longest, g.period);
  // the least residual among the starts that converged; among all where none did
  RingFit best;
  double best_cost = INFINITY;
  for (const double s1 : {longest / 10.0, longest / 3.0})
    for (const double s2 : {longest, 5.0 * longest}) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(kDecay + kPerRing * rings);
      x[1] = std::log(s1), x[3] = std::log(s2);
      for (Eigen::Index q = 0; q < rings; ++q) {
        const Ring& g = guesses[static_cast<std::size_t>(q)];
        x[kDecay + kPerRing * q + 2] = std::log(g.lifetime > 0.0 ? g.lifetime : g.period);
        x[kDecay + kPerRing * q + 3] = 2.0 * std::numbers::pi / g.period;
      }
      linear_amplitudes(c, dt, lags, x);
      double cost = INFINITY;
      const RingFit f = unpack(x, cost, lags, minimise(c, dt, lags, x, cost));
      const bool better = (f.converged && !best.converged) || (f.converged == best.converged && cost < best_cost);
      if (better) best_cost = cost, best = f;
    }
  return best;
}

RingFit refit_rings(const std::vector<double>& c, double dt, const RingFit& from) {
  const Eigen::Index rings = static_cast<Eigen::Index>(from.rings.size());
  const Eigen::Index lags = std::min(static_cast<Eigen::Index>(from.lags), static_cast<Eigen::Index>(c.size()));
  if (!from.converged || lags < kDecay + kPerRing * rings + 4) return {};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kDecay + kPerRing * rings);
  x[0] = from.decay[0], x[1] = std::log(from.decay[1]), x[2] = from.decay[2], x[3] = std::log(from.decay[3]);
  for (Eigen::Index q = 0; q < rings; ++q) {
    const Ring& g = from.rings[static_cast<std::size_t>(q)];
    const Eigen::Index o = kDecay + kPerRing * q;
    x[o] = g.weight, x[o + 1] = g.sine, x[o + 2] = std::log(g.lifetime), x[o + 3] = 2.0 * std::numbers::pi / g.period;
  }
  double cost = INFINITY;
  const bool minimum = minimise(c, dt, lags, x, cost);
  return unpack(x, cost, lags, minimum);
}

}  // namespace grainflow
