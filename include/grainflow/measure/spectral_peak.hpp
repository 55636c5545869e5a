#pragma once
// The oscillations in a normalised correlation function c(t), sampled at lags k dt
// (k = 0 .. n-1): the peaks of its cosine transform, the power spectrum of the signal behind it
// (Wiener-Khinchin),
//   S(omega) = dt [c_0 + 2 sum_{k>=1} w_k c_k cos(omega k dt)],  w_k = cos^2(pi k / (2 n)),
// a half Hann taper, so that the cut at the last lag does not ring. Since w_0 = 1,
// (1/pi) int_0^{pi/dt} S domega = c_0: S spreads c's variance over the frequencies. Each local
// maximum is read by its prominence: its height above the higher of the lowest points of S
// between it and a higher maximum (or the end of the search) on either side, times its half width
// at half that height, a Lorentzian's area and so roughly its share of c_0. That area ranks the
// peaks and starts a fit in time, which reads them (measure/ring_fit.hpp): beside a decay the area
// is only a rough share (the base sits on the decay's slope).
#include <cstddef>
#include <vector>

namespace grainflow {

struct SpectralPeak {
  bool found = false;       // S has a local maximum inside [min_period, max_period]
  double period = 0.0;      // 2 pi / omega at the maximum [the unit of dt]
  double weight = 0.0;      // the prominence's area: height above the base x half width
  double half_width = 0.0;  // at half the prominence [1 / the unit of dt]: a ring's 1 / lifetime
  double band_low_period = 0.0, band_high_period = 0.0;  // how far the prominence's walk reached, as periods
  // the side whose minimum set the base ran to the end of the periods searched, S still falling:
  // the peak may stand higher than it reads
  bool band_clipped = false;
};

// S at each omega
std::vector<double> cosine_spectrum(const std::vector<double>& c, double dt, const std::vector<double>& omega);

// every local maximum of S with its period in [min_period, max_period], the largest area first,
// on a grid four times finer than the taper's resolution 2 pi / (n dt)
std::vector<SpectralPeak> oscillations(const std::vector<double>& c, double dt, double min_period, double max_period);

// the first of them (found = false where there is none)
SpectralPeak strongest_oscillation(const std::vector<double>& c, double dt, double min_period, double max_period);

}  // namespace grainflow
