#pragma once
// Decay rate beta of an exponential tail p(x) ~ exp(-beta x): weighted least squares of ln p
// against x over the bins with x >= x_min holding at least min_count counts (weights = counts,
// since var(ln p) ~ 1/count for Poisson counts).
#include <cstddef>
#include <vector>

#include "grainflow/measure/histogram.hpp"

namespace grainflow {

struct TailFit {
  double beta = 0.0;
  double beta_stderr = 0.0;  // from the fit residuals: counts only, not time correlation
  int bins = 0;
  bool ok = false;
};

// pdf's x axis is divided by `scale` (e.g. delta f) before the fit
TailFit exponential_tail(const Pdf& pdf, double scale, double x_min, double min_count = 10.0);

// beta of a run whose |f_y| histogram is kept in consecutive groups of samples, with its
// standard error by the delete-one-group jackknife (Quenouille 1956; Efron & Stein 1981, Ann.
// Statist. 9, 586; for consecutive blocks of a time series, Kunsch 1989, Ann. Statist. 17,
// 1217): beta is refitted on every union of all groups but one, on the whole's 200 linear bins
// and the bins its fit used, scaled by that union's own delta f (scale_without[g]), and
//   stderr^2 = (g - 1)/g sum_g (beta_(-g) - mean)^2.
// Why not the scatter of fits to single groups: each group holds 1/g of the counts, so its fit
// stops at a lower x (bins of at least 10 counts) and reads a different part of a curved tail;
// that scatter overstated beta's error by about 1.7x against the seeds (docs/error-bars.md).
struct TailEstimate {
  TailFit fit;               // on the union of all groups, scaled by scale_all
  double stderr_ = 0.0;      // NaN with fewer than 3 successful leave-one-out fits
  std::size_t replicas = 0;  // successful leave-one-out fits
};
TailEstimate exponential_tail_jackknife(const std::vector<FineHistogram>& groups, double scale_all,
                                        const std::vector<double>& scale_without, double x_min);

// the delete-one jackknife's standard error from the g leave-one-out estimates
double jackknife_stderr(const std::vector<double>& leave_one_out);

}  // namespace grainflow
