#include "grainflow/measure/exponential_tail.hpp"

#include <cmath>

namespace grainflow {

TailFit exponential_tail(const Pdf& pdf, double scale, double x_min, double min_count) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  int bins = 0;
  struct P {
    double x, y, w;
  };
  std::vector<P> pts;
  for (std::size_t b = 0; b < pdf.density.size(); ++b) {
    const double x = 0.5 * (pdf.edges[b] + pdf.edges[b + 1]) / scale;
    if (x < x_min || pdf.counts[b] < min_count) continue;
    const double y = std::log(pdf.density[b] * scale), w = pdf.counts[b];
    pts.push_back({x, y, w});
    sw += w;
    sx += w * x;
    sy += w * y;
    sxx += w * x * x;
    sxy += w * x * y;
    ++bins;
  }
  TailFit out;
  out.bins = bins;
  const double det = sw * sxx - sx * sx;
  if (bins < 3 || det <= 0.0) return out;
  const double slope = (sw * sxy - sx * sy) / det, icpt = (sy - slope * sx) / sw;
  double chi2 = 0.0;
  for (const P& p : pts) chi2 += p.w * (p.y - icpt - slope * p.x) * (p.y - icpt - slope * p.x);
  out.beta = -slope;
  out.beta_stderr = std::sqrt(chi2 / (bins - 2) * sw / det);
  out.ok = true;
  return out;
}

}  // namespace grainflow
