#pragma once
// Decay rate beta of an exponential tail p(x) ~ exp(-beta x): weighted least squares of ln p
// against x over the bins with x >= x_min holding at least min_count counts (weights = counts,
// since var(ln p) ~ 1/count for Poisson counts).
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

}  // namespace grainflow
