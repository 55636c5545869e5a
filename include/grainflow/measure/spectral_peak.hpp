#pragma once
// The oscillations in a normalised correlation function c(t), sampled at lags k dt
// (k = 0 .. n-1): the peaks of its cosine transform, the power spectrum of the signal behind it
// (Wiener-Khinchin),
//   S(omega) = dt [c_0 + 2 sum_{k>=1} w_k c_k cos(omega k dt)],  w_k = cos^2(pi k / (2 n)),
// a half Hann taper, so that the cut at the last lag does not ring. Since w_0 = 1,
// (1/pi) int_0^{pi/dt} S domega = c_0: S spreads c's variance over the frequencies, and the
// peak's `weight` is its share of c_0, read as a Lorentzian's above a straight baseline across
// its band (to the nearer minimum of S and as far on the other side), i.e. what the smooth
// decay would not give.
#include <cstddef>
#include <vector>

namespace grainflow {

struct SpectralPeak {
  bool found = false;   // S has a local maximum inside [min_period, max_period]
  double period = 0.0;  // 2 pi / omega at the maximum [the unit of dt]
  double weight = 0.0;  // the peak's share of c_0 (height above the baseline x half width)
  double half_width = 0.0;  // the half width at half height [1 / the unit of dt]: a ring's 1 / lifetime
  double band_low_period = 0.0, band_high_period = 0.0;  // the band's edges as periods
  // the band reaches the end of the periods searched: the peak may hold more than it reads
  bool band_clipped = false;
};

// S at each omega
std::vector<double> cosine_spectrum(const std::vector<double>& c, double dt, const std::vector<double>& omega);

// every local maximum of S with its period in [min_period, max_period], the largest weight first,
// on a grid four times finer than the taper's resolution 2 pi / (n dt)
std::vector<SpectralPeak> oscillations(const std::vector<double>& c, double dt, double min_period, double max_period);

// the first of them (found = false where there is none)
SpectralPeak strongest_oscillation(const std::vector<double>& c, double dt, double min_period, double max_period);

// the weights of several peaks added: the share of c_0 they hold together
double summed_weight(const std::vector<SpectralPeak>& peaks);

// the same peak read again from another estimate of c (a jackknife replicate): the local maximum
// of S inside `near`'s band, the highest, its weight over the same band; found = false
// if S has none there
SpectralPeak oscillation_near(const std::vector<double>& c, double dt, const SpectralPeak& near);

}  // namespace grainflow
