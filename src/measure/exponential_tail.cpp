#include "grainflow/measure/exponential_tail.hpp"

#include <cmath>
#include <stdexcept>

namespace grainflow {

namespace {

// the bins of `pdf` a fit with x >= x_min and at least min_count counts uses
std::vector<bool> tail_bins(const Pdf& pdf, double scale, double x_min, double min_count) {
  std::vector<bool> use(pdf.density.size(), false);
  for (std::size_t b = 0; b < pdf.density.size(); ++b)
    use[b] = 0.5 * (pdf.edges[b] + pdf.edges[b + 1]) / scale >= x_min && pdf.counts[b] >= min_count;
  return use;
}

// weighted least squares of ln p against x over the selected bins that hold any count
TailFit fit_bins(const Pdf& pdf, double scale, const std::vector<bool>& use) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  int bins = 0;
  struct P {
    double x, y, w;
  };
  std::vector<P> pts;
  for (std::size_t b = 0; b < pdf.density.size(); ++b) {
    if (!use[b] || !(pdf.counts[b] > 0.0)) continue;
    const double x = 0.5 * (pdf.edges[b] + pdf.edges[b + 1]) / scale;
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

}  // namespace

TailFit exponential_tail(const Pdf& pdf, double scale, double x_min, double min_count) {
  return fit_bins(pdf, scale, tail_bins(pdf, scale, x_min, min_count));
}

double jackknife_stderr(const std::vector<double>& leave_one_out) {
  const auto g = static_cast<double>(leave_one_out.size());
  if (leave_one_out.size() < 2) return NAN;
  double mean = 0.0;
  for (double v : leave_one_out) mean += v / g;
  double ss = 0.0;
  for (double v : leave_one_out) ss += (v - mean) * (v - mean);
  return std::sqrt((g - 1.0) / g * ss);
}

TailEstimate exponential_tail_jackknife(const std::vector<FineHistogram>& groups, double scale_all,
                                        const std::vector<double>& scale_without, double x_min) {
  if (scale_without.size() != groups.size())
    throw std::invalid_argument("exponential_tail_jackknife: one scale per left-out group");
  constexpr std::size_t kBins = 200;
  TailEstimate out;
  if (groups.empty()) return out;
  FineHistogram all = groups.front();
  for (std::size_t g = 1; g < groups.size(); ++g) all.merge(groups[g]);
  const Pdf layout = all.linear_pdf(kBins);
  const std::vector<bool> use = tail_bins(layout, scale_all, x_min, 10.0);
  out.fit = fit_bins(layout, scale_all, use);
  std::vector<double> betas;
  for (std::size_t left = 0; left < groups.size() && groups.size() >= 3; ++left) {
    const std::size_t seed = left == 0 ? 1 : 0;  // a copy keeps the groups' binning
    FineHistogram rest = groups[seed];
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (g != left && g != seed) rest.merge(groups[g]);
    // the same bins as the whole: a layout or a bin choice that moved with the left-out group
    // (its largest force sets the range; the 10-count threshold) would make beta a jumpy
    // function of the data, which the jackknife overstates
    const TailFit t = fit_bins(rest.on_edges_of(layout), scale_without[left], use);
    if (t.ok) betas.push_back(t.beta);
  }
  out.replicas = betas.size();
  out.stderr_ = betas.size() >= 3 ? jackknife_stderr(betas) : NAN;
  return out;
}

}  // namespace grainflow
