#pragma once
// The mean of a time-correlated series and its standard error, from the integrated
// autocovariance summed by Geyer's initial monotone sequence estimator (Geyer 1992, Statist.
// Sci. 7, 473, section 3.3), with the bias of subtracting the series' own mean corrected as in
// Wolff 2004 (Comput. Phys. Commun. 156, 143, eq. 49).
//
// Why this estimator (docs/error-bars.md): on series as short as a run's (300 samples), blocking
// with at least 8 blocks reports 0.84x the true error at a correlation time of 5 samples and
// 0.66x at n/20; windowed sums (Sokal, Wolff) stop where a fast mode has decayed and miss a slow
// one of small amplitude; the monotone sequence follows the autocovariance for as long as it is
// positive, so a slow drift widens the error instead of hiding in it.
#include <cstddef>
#include <vector>

namespace grainflow {

// Fewer effectively independent samples than this and the error is reported as approximate:
// the error of the error is then above about 1/sqrt(2 n_eff) = 16%, and a few slow fluctuations
// may not be seen at all.
inline constexpr double kMinReliableSamples = 20.0;

struct MeanError {
  double mean = 0.0;
  double stderr_ = 0.0;      // standard error of the mean
  double tau_int = 0.5;      // integrated autocorrelation time [samples]: var(mean) = 2 tau var / n
  double n_effective = 0.0;  // n / (2 tau_int): effectively independent samples
  std::size_t window = 0;    // the last lag summed
  std::size_t samples = 0;
  bool reliable = false;  // n_effective >= kMinReliableSamples and the sequence ended inside n/2
};

MeanError mean_error(const std::vector<double>& series);

// The delete-one-group jackknife of an estimate whose groups are correlated in time (each
// group's data overlap the next groups', as the windows of a mean square displacement do):
// its pseudo-values g theta - (g - 1) theta_(-k), k = 0 .. g-1 (Quenouille 1956; Efron & Stein
// 1981), are a series whose mean is the bias-corrected estimate, and whose mean's error by
// mean_error() counts their correlation. For independent groups it is the plain jackknife's.
MeanError correlated_jackknife(double estimate, const std::vector<double>& leave_one_out);

}  // namespace grainflow
