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

// Levenberg-Marquardt with Marquardt's scaling (J^T J + lambda diag(J^T J)) delta = -J^T r;
// returns the least squared residual reached
double minimise(const std::vector<double>& c, double dt, Eigen::Index lags, Eigen::VectorXd& x) {
  Eigen::VectorXd r, r_try;
  Eigen::MatrixXd j;
  double cost = residuals(c, dt, lags, x, r, &j), lambda = 1e-3;
  for (int it = 0; it < 400 && std::isfinite(cost); ++it) {
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd g = j.transpose() * r;
    bool stepped = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd delta = a.ldlt().solve(-g);
      const Eigen::VectorXd x_try = x + delta;
      const double cost_try = residuals(c, dt, lags, x_try, r_try, nullptr);
      if (std::isfinite(cost_try) && cost_try < cost) {
        const bool done = cost - cost_try <= 1e-12 * cost || delta.norm() <= 1e-10 * (x.norm() + 1e-10);
        x = x_try, lambda = std::max(lambda / 3.0, 1e-12);
        cost = residuals(c, dt, lags, x, r, &j);
        stepped = !done;
        break;
      }
      lambda *= 4.0;
    }
    if (!stepped) break;
  }
  return cost;
}

// the amplitudes b_1, b_2, A_r, B_r that fit best with the times and frequencies of x held
void linear_amplitudes(const std::vector<double>& c, double dt, Eigen::Index lags, Eigen::VectorXd& x) {
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  Eigen::VectorXd zeroed = x;
  zeroed[0] = zeroed[2] = 0.0;
  for (Eigen::Index q = 0; q < rings_in(x); ++q) zeroed[kDecay + kPerRing * q] = zeroed[kDecay + kPerRing * q + 1] = 0.0;
  residuals(c, dt, lags, zeroed, r, &j);  // r = -c; the amplitude columns do not depend on the amplitudes
  std::vector<Eigen::Index> columns = {0, 2};
  for (Eigen::Index q = 0; q < rings_in(x); ++q) columns.push_back(kDecay + kPerRing * q), columns.push_back(kDecay + kPerRing * q + 1);
  Eigen::MatrixXd design(lags, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t i = 0; i < columns.size(); ++i) design.col(static_cast<Eigen::Index>(i)) = j.col(columns[i]);
  const Eigen::VectorXd amplitudes = design.colPivHouseholderQr().solve(-r);
  for (std::size_t i = 0; i < columns.size(); ++i) x[columns[i]] = amplitudes[static_cast<Eigen::Index>(i)];
}

RingFit unpack(const Eigen::VectorXd& x, double cost, Eigen::Index lags) {
  RingFit f;
  f.decay = {x[0], std::exp(x[1]), x[2], std::exp(x[3])};
  f.lags = static_cast<std::size_t>(lags);
  f.rms = std::sqrt(cost / static_cast<double>(lags));
  f.converged = std::isfinite(cost);
  for (Eigen::Index q = 0; q < rings_in(x); ++q) {
    const Eigen::Index o = kDecay + kPerRing * q;
    Ring g;
    g.weight = x[o], g.sine = x[o + 1], g.lifetime = std::exp(x[o + 2]);
    g.period = x[o + 3] > 0.0 ? 2.0 * std::numbers::pi / x[o + 3] : 0.0;
    f.converged = f.converged && std::isfinite(g.weight) && std::isfinite(g.lifetime) && g.period > 0.0;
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
  RingFit best;
  double best_cost = INFINITY;
  for (const double s1 : {longest / 10.0, longest / 3.0})
    for (const double s2 : {longest, 5.0 * longest}) {
      Eigen::VectorXd x(kDecay + kPerRing * rings);
      x[1] = std::log(s1), x[3] = std::log(s2);
      for (Eigen::Index q = 0; q < rings; ++q) {
        const Ring& g = guesses[static_cast<std::size_t>(q)];
        x[kDecay + kPerRing * q + 2] = std::log(g.lifetime > 0.0 ? g.lifetime : g.period);
        x[kDecay + kPerRing * q + 3] = 2.0 * std::numbers::pi / g.period;
      }
      linear_amplitudes(c, dt, lags, x);
      const double cost = minimise(c, dt, lags, x);
      if (cost < best_cost) best_cost = cost, best = unpack(x, cost, lags);
    }
  return best;
}

RingFit refit_rings(const std::vector<double>& c, double dt, const RingFit& from) {
  const Eigen::Index rings = static_cast<Eigen::Index>(from.rings.size());
  const Eigen::Index lags = std::min(static_cast<Eigen::Index>(from.lags), static_cast<Eigen::Index>(c.size()));
  if (!from.converged || lags < kDecay + kPerRing * rings + 4) return {};
  Eigen::VectorXd x(kDecay + kPerRing * rings);
  x[0] = from.decay[0], x[1] = std::log(from.decay[1]), x[2] = from.decay[2], x[3] = std::log(from.decay[3]);
  for (Eigen::Index q = 0; q < rings; ++q) {
    const Ring& g = from.rings[static_cast<std::size_t>(q)];
    const Eigen::Index o = kDecay + kPerRing * q;
    x[o] = g.weight, x[o + 1] = g.sine, x[o + 2] = std::log(g.lifetime), x[o + 3] = 2.0 * std::numbers::pi / g.period;
  }
  const double cost = minimise(c, dt, lags, x);
  return unpack(x, cost, lags);
}

}  // namespace grainflow
