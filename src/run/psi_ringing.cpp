#include "grainflow/run/psi_ringing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "grainflow/measure/mean_error.hpp"
#include "grainflow/measure/spectral_peak.hpp"
#include "grainflow/run/observable_estimate.hpp"

namespace grainflow {

namespace {

// a spectral peak as the fit's start: its ring, and how far the fit may move its frequency
struct Candidate {
  Ring guess;
  double omega = 0.0, reach = 0.0;
};

// the spectrum's peaks as the fit's starting rings, on a grid four times finer than the taper's
// resolution: each local maximum of S with its prominence (its height above the higher of the
// lowest points between it and a higher maximum, or the end of the search, on either side) and
// its half width at half that height. Prominence, not the nearest minimum: two resolved rings side
// by side (psi at (0.001, 1e-3), 4x10^4 grains, maxima at 10.4 and 9.7 t_i) dip between them, and
// a band closed at the dip read each as a fraction of itself. Ranked by prominence x half width
// (a Lorentzian's area), each at least kRingCandidateWeight, none within two resolutions of a
// stronger one, at most kMaxRings.
std::vector<Candidate> candidates(const std::vector<double>& psi, double dt) {
  const double longest = dt * static_cast<double>(psi.size() > 0 ? psi.size() - 1 : 0);
  const double resolution = 2.0 * std::numbers::pi / (static_cast<double>(psi.size()) * dt);
  std::vector<double> omega;
  for (double w = 2.0 * std::numbers::pi / (0.5 * longest); w <= 2.0 * std::numbers::pi / (4.0 * dt); w += 0.25 * resolution)
    omega.push_back(w);
  if (psi.size() < 4 || omega.size() < 3) return {};
  const std::vector<double> s = cosine_spectrum(psi, dt, omega);
  const std::size_t n = s.size();
  struct Peak {
    std::size_t at;
    double area, half_width;
  };
  std::vector<Peak> peaks;
  for (std::size_t m = 1; m + 1 < n; ++m) {
    if (!(s[m] > s[m - 1] && s[m] >= s[m + 1])) continue;
    // the lowest point on each side before a higher maximum or the end
    double low_left = s[m], low_right = s[m];
    for (std::size_t i = m; i-- > 0 && s[i] <= s[m];) low_left = std::min(low_left, s[i]);
    for (std::size_t i = m + 1; i < n && s[i] <= s[m]; ++i) low_right = std::min(low_right, s[i]);
    const double prominence = s[m] - std::max(low_left, low_right), half = s[m] - 0.5 * prominence;
    if (!(prominence > 0.0)) continue;
    std::size_t lo = m, hi = m;
    while (lo > 0 && s[lo - 1] > half) --lo;
    while (hi + 1 < n && s[hi + 1] > half) ++hi;
    const double half_width = 0.5 * (omega[std::min(hi + 1, n - 1)] - omega[lo > 0 ? lo - 1 : 0]);
    peaks.push_back({m, prominence * half_width, half_width});
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.area > b.area; });
  std::vector<Candidate> out;
  for (const Peak& p : peaks) {
    if (p.area < kRingCandidateWeight || out.size() == kMaxRings) break;
    const double w = omega[p.at];
    if (std::any_of(out.begin(), out.end(), [&](const Candidate& c) { return std::abs(c.omega - w) < 2.0 * resolution; }))
      continue;
    Candidate c;
    c.guess.period = 2.0 * std::numbers::pi / w;
    c.guess.lifetime = std::clamp(1.0 / p.half_width, 0.5 * c.guess.period, longest);
    c.omega = w;
    // the fit reads the peak the spectrum found, not another: a ring that leaves its peak's
    // half width (twice, or two resolutions where the peak is narrower) has joined a neighbour
    c.reach = 2.0 * std::max(p.half_width, resolution);
    out.push_back(c);
  }
  return out;
}

// the index of the ring to drop, or -1 where every ring holds: too weak, too damped, outside the
// periods searched, moved off its peak, or overlapping a stronger one; the weakest such first
long failing_ring(const RingFit& f, const std::vector<Candidate>& from, double dt, double longest) {
  long worst = -1;
  auto weaker = [&](std::size_t i) { return worst < 0 || f.rings[i].weight < f.rings[static_cast<std::size_t>(worst)].weight; };
  for (std::size_t i = 0; i < f.rings.size(); ++i) {
    const Ring& r = f.rings[i];
    const double omega = 2.0 * std::numbers::pi / r.period;
    bool fails = r.weight < kRingingPeakWeight || r.quality() < kMinRingQuality || r.period < 4.0 * dt ||
                 r.period > 0.5 * longest || std::abs(omega - from[i].omega) > from[i].reach;
    for (std::size_t j = 0; j < f.rings.size() && !fails; ++j) {
      const Ring& s = f.rings[j];
      const double gap = std::abs(omega - 2.0 * std::numbers::pi / s.period);
      fails = j != i && s.weight > r.weight && gap < 1.0 / r.lifetime + 1.0 / s.lifetime;
    }
    if (fails && weaker(i)) worst = static_cast<long>(i);
  }
  return worst;
}

double fit_window(const std::vector<Candidate>& rings, double longest) {
  double period = 0.0;
  for (const Candidate& r : rings) period = std::max(period, r.guess.period);
  return std::min(longest, kRingFitPeriods * period);
}

double summed_ring_weight(const RingFit& f) {
  double sum = 0.0;
  for (const Ring& r : f.rings) sum += r.weight;
  return sum;
}

}  // namespace

RingFit psi_rings(const std::vector<double>& psi, double dt) {
  const double longest = dt * static_cast<double>(psi.size() > 0 ? psi.size() - 1 : 0);
  std::vector<Candidate> from = candidates(psi, dt);
  while (!from.empty()) {
    std::vector<Ring> guesses;
    for (const Candidate& c : from) guesses.push_back(c.guess);
    const RingFit f = fit_rings(psi, dt, guesses, fit_window(from, longest));
    if (!f.converged) {  // a weak candidate's ring can run off (its lifetime to 0): fit without it
      from.pop_back();
      continue;
    }
    const long drop = failing_ring(f, from, dt, longest);
    if (drop < 0) {
      RingFit sorted = f;
      std::stable_sort(sorted.rings.begin(), sorted.rings.end(), [](const Ring& a, const Ring& b) { return a.weight > b.weight; });
      return sorted;
    }
    from.erase(from.begin() + drop);
  }
  return {};
}

nlohmann::json psi_ringing(const Autocorrelation& psi, std::size_t first_group, double dt) {
  const std::size_t groups = psi.groups();
  const Autocorrelation::LagSums all = psi.lag_sums(first_group, groups);
  std::vector<double> whole = Autocorrelation::psi_of(all);
  // the delete-one-group replicates, and the lags they all reach
  std::vector<std::vector<double>> replicates;
  std::size_t lags = whole.size();
  for (std::size_t g = first_group; g < groups; ++g) {
    Autocorrelation::LagSums rest = all;
    const Autocorrelation::LagSums one = psi.lag_sums(g, g + 1);
    for (std::size_t l = 0; l < rest.c.size(); ++l) rest.c[l] -= one.c[l], rest.count[l] -= one.count[l];
    replicates.push_back(Autocorrelation::psi_of(rest));
    lags = std::min(lags, replicates.back().size());
  }
  whole.resize(lags);
  const RingFit fit = psi_rings(whole, dt);
  if (fit.rings.empty()) return {{"found", false}, {"method", kRingingMethod}};
  // every ring fitted again in each replicate, from the whole's
  std::vector<double> periods, weights, lifetimes, weights_all;
  bool every_replicate = true;
  for (std::vector<double>& r : replicates) {
    r.resize(lags);
    const RingFit again = refit_rings(r, dt, fit);
    every_replicate = every_replicate && again.converged;
    if (!again.converged) break;
    periods.push_back(again.rings.front().period), weights.push_back(again.rings.front().weight);
    lifetimes.push_back(again.rings.front().lifetime), weights_all.push_back(summed_ring_weight(again));
  }
  // psi's groups overlap in time (an origin's lags reach 3 groups on), so the pseudo-values are
  // a correlated series: correlated_jackknife counts that, as for the diffusion's MSD
  const bool errors = every_replicate && replicates.size() >= 4;
  const Ring& strongest = fit.rings.front();
  const MeanError w = errors ? correlated_jackknife(strongest.weight, weights) : MeanError{};
  auto stderr_of = [&](double estimate, const std::vector<double>& loo) -> nlohmann::json {
    return errors ? or_null(correlated_jackknife(estimate, loo).stderr_) : nlohmann::json(nullptr);
  };
  nlohmann::json listed = nlohmann::json::array();
  for (const Ring& r : fit.rings) listed.push_back({{"period", r.period}, {"weight", r.weight}, {"lifetime", r.lifetime}});
  const double fit_to = static_cast<double>(fit.lags - 1) * dt;
  return {{"found", true},
          {"significant", errors ? nlohmann::json(strongest.weight > kSignificantRinging * w.stderr_) : nlohmann::json(nullptr)},
          {"period", strongest.period},
          {"period_stderr", stderr_of(strongest.period, periods)},
          {"weight", strongest.weight},
          {"weight_stderr", errors ? or_null(w.stderr_) : nlohmann::json(nullptr)},
          {"weight_n_eff", errors ? nlohmann::json(w.n_effective) : nlohmann::json(nullptr)},
          {"lifetime", strongest.lifetime},
          {"lifetime_stderr", stderr_of(strongest.lifetime, lifetimes)},
          {"quality", strongest.quality()},
          {"sine", strongest.sine},
          {"fit_to", fit_to},
          {"window_short", fit_to < 3.0 * strongest.lifetime},
          {"rms", fit.rms},
          {"weight_all_peaks", summed_ring_weight(fit)},
          {"weight_all_peaks_stderr", stderr_of(summed_ring_weight(fit), weights_all)},
          {"peaks", listed},
          {"method", kRingingMethod}};
}

}  // namespace grainflow
