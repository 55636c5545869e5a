#pragma once
// Damped rings in a normalised correlation function c(t), sampled at lags k dt, fitted in time
// (issue 33, docs/model.md section 16):
//   c(t) = b_1 e^{-t/s_1} + b_2 e^{-t/s_2} + sum_r e^{-t/tau_r} (A_r cos(omega_r t) + B_r sin(omega_r t)),
// a smooth decay of two exponentials and the rings, by least squares over the lags up to
// `fit_to` (Levenberg-Marquardt, Marquardt's diagonal scaling, analytic Jacobian). A ring's
// weight is A_r, its value at t = 0, hence its share of c(0): the same quantity a spectral peak's
// area reads (measure/spectral_peak.hpp), without the band that reading needs. The spectrum finds
// where the rings are; the fit reads them. Why both: where the smooth decay is slow and the
// window long (psi at (0.001, 1e-3), 4x10^4 grains: a decay of ~70 t_i, a window of 222 t_i),
// the spectrum's noise wiggles inside the peak and its band closes to a fraction of the peak's
// width, reading a ring of 0.14 as 0.02; the fit reads 0.13-0.16 by every window and decay tried.
#include <array>
#include <cstddef>
#include <numbers>
#include <vector>

namespace grainflow {

struct Ring {
  double weight = 0.0;    // A: the ring's part of c(0)
  double sine = 0.0;      // B: its sine part (a damped oscillator's velocity correlation has -A / (omega tau))
  double period = 0.0;    // 2 pi / omega [the unit of dt]
  double lifetime = 0.0;  // tau [the unit of dt]
  // Q = pi tau / T: the periods over which its amplitude falls by e^-pi
  double quality() const { return std::numbers::pi * lifetime / period; }
};

struct RingFit {
  // a minimum reached (Levenberg-Marquardt stopped by its tolerances, not its iteration cap), every
  // parameter finite, every lifetime and period positive
  bool converged = false;
  std::vector<Ring> rings;        // in the order of the guesses
  std::array<double, 4> decay{};  // b_1, s_1, b_2, s_2
  double rms = 0.0;               // the residual's root mean square over the fitted lags
  std::size_t lags = 0;           // lags fitted, 0 .. lags - 1

  // the rings' weights added: the share of c(0) they hold together
  double summed_weight() const {
    double sum = 0.0;
    for (const Ring& r : rings) sum += r.weight;
    return sum;
  }
  // the fit's window holds fewer than 3 of the first ring's lifetimes: its lifetime and the
  // decay's then trade off
  bool window_short(double dt) const {
    return !rings.empty() && static_cast<double>(lags - 1) * dt < 3.0 * rings.front().lifetime;
  }
};

// the rings near the guesses (period and lifetime used; weights found by the fit), the decay
// tried from four starts (s_1 = T/10 or T/3, s_2 = T or 5 T of the longest guessed period) with
// every amplitude by linear least squares first; the least residual kept
RingFit fit_rings(const std::vector<double>& c, double dt, const std::vector<Ring>& guesses, double fit_to);

// the same model fitted again to another estimate of c (a jackknife replicate), from `from`
RingFit refit_rings(const std::vector<double>& c, double dt, const RingFit& from);

}  // namespace grainflow
