#include "grainflow/run/psi_ringing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "grainflow/measure/mean_error.hpp"
#include "grainflow/measure/spectral_peak.hpp"
#include "grainflow/run/observable_estimate.hpp"

namespace grainflow {

namespace {

double omega_of(const Ring& r) { return 2.0 * std::numbers::pi / r.period; }

// a spectral peak as the fit's start: its ring, and how far the fit may move its frequency
struct Candidate {
  Ring guess;
  double omega = 0.0, reach = 0.0;
};

// the spectrum's peaks (ranked by their prominence's area, measure/spectral_peak.hpp) as the
// fit's starting rings: each of area at least kRingCandidateWeight, none within two of the
// taper's resolutions of a stronger one, at most kMaxRings
std::vector<Candidate> candidates(const std::vector<double>& psi, double dt) {
  if (!(dt > 0.0) || psi.size() < 4) return {};
  const double longest = dt * static_cast<double>(psi.size() - 1);
  const double resolution = 2.0 * std::numbers::pi / (static_cast<double>(psi.size()) * dt);
  std::vector<Candidate> out;
  for (const SpectralPeak& p : oscillations(psi, dt, 4.0 * dt, 0.5 * longest)) {
    if (p.weight < kRingCandidateWeight || out.size() == kMaxRings) break;
    const double omega = 2.0 * std::numbers::pi / p.period;
    auto near = [&](const Candidate& c) { return std::abs(c.omega - omega) < 2.0 * resolution; };
    if (std::any_of(out.begin(), out.end(), near)) continue;
    Candidate c;
    c.guess.period = p.period;
    c.guess.lifetime = std::clamp(p.half_width > 0.0 ? 1.0 / p.half_width : p.period, 0.5 * p.period, longest);
    c.omega = omega;
    // the fit reads the peak the spectrum found, not another: a ring that leaves its peak's
    // half width (twice, or two resolutions where the peak is narrower) has joined a neighbour
    c.reach = 2.0 * std::max(p.half_width, resolution);
    out.push_back(c);
  }
  return out;
}

// the ring to drop, where one fails: first by its own rules (too weak, too damped, outside the
// periods searched, moved off its peak), the weakest such first; then, among rings that pass
// those, the weaker of two that overlap (frequencies closer than their summed half widths)
std::optional<std::size_t> failing_ring(const RingFit& f, const std::vector<Candidate>& from, double dt,
                                        double longest) {
  std::optional<std::size_t> worst;
  auto keep_weakest = [&](std::size_t i) {
    if (!worst || f.rings[i].weight < f.rings[*worst].weight) worst = i;
  };
  for (std::size_t i = 0; i < f.rings.size(); ++i) {
    const Ring& r = f.rings[i];
    if (r.weight < kRingingPeakWeight || r.quality() < kMinRingQuality || r.period < 4.0 * dt ||
        r.period > 0.5 * longest || std::abs(omega_of(r) - from[i].omega) > from[i].reach)
      keep_weakest(i);
  }
  if (worst) return worst;
  for (std::size_t i = 0; i < f.rings.size(); ++i)
    for (std::size_t j = 0; j < f.rings.size(); ++j) {
      const Ring &r = f.rings[i], &s = f.rings[j];
      if (j != i && s.weight > r.weight && std::abs(omega_of(r) - omega_of(s)) < 1.0 / r.lifetime + 1.0 / s.lifetime)
        keep_weakest(i);
    }
  return worst;
}

double fit_window(const std::vector<Candidate>& rings, double longest) {
  double period = 0.0;
  for (const Candidate& r : rings) period = std::max(period, r.guess.period);
  return std::min(longest, kRingFitPeriods * period);
}

// a replicate's ring is the whole's where it stays within the whole ring's half width (1 / its
// lifetime) of its frequency: a replicate's fit that swapped or merged rings is not a reading of it
bool same_ring(const Ring& replicate, const Ring& whole) {
  return std::isfinite(replicate.weight) && replicate.period > 0.0 &&
         std::abs(omega_of(replicate) - omega_of(whole)) <= 1.0 / whole.lifetime;
}

}  // namespace

RingFit psi_rings(const std::vector<double>& psi, double dt) {
  const double longest = dt * static_cast<double>(psi.size() > 0 ? psi.size() - 1 : 0);
  std::vector<Candidate> from = candidates(psi, dt);
  while (!from.empty()) {
    std::vector<Ring> guesses;
    for (const Candidate& c : from) guesses.push_back(c.guess);
    const RingFit f = fit_rings(psi, dt, guesses, fit_window(from, longest));
    std::optional<std::size_t> drop;
    if (!f.converged) {
      // the ring whose parameters ran off (a non-finite weight or lifetime), else the
      // lowest-ranked candidate
      for (std::size_t i = 0; i < f.rings.size() && !drop; ++i)
        if (!(std::isfinite(f.rings[i].weight) && std::isfinite(f.rings[i].lifetime) && f.rings[i].lifetime > 0.0))
          drop = i;
      if (!drop) drop = from.size() - 1;
    } else {
      drop = failing_ring(f, from, dt, longest);
    }
    if (!drop) {
      RingFit sorted = f;
      auto stronger = [](const Ring& a, const Ring& b) { return a.weight > b.weight; };
      std::stable_sort(sorted.rings.begin(), sorted.rings.end(), stronger);
      return sorted;
    }
    from.erase(from.begin() + static_cast<std::ptrdiff_t>(*drop));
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
  nlohmann::json out = {{"method", kRingingMethod}, {"method_version", kRingingMethodVersion}};
  if (fit.rings.empty()) {
    out["found"] = false;
    return out;
  }
  // every ring fitted again in each replicate, from the whole's; the strongest's errors need it
  // read in every replicate, the sum's every ring
  std::vector<double> periods, weights, lifetimes, weights_all;
  bool strongest_everywhere = true, all_everywhere = true;
  for (std::vector<double>& r : replicates) {
    r.resize(lags);
    const RingFit again = refit_rings(r, dt, fit);
    bool strongest_read = again.converged && same_ring(again.rings.front(), fit.rings.front());
    bool all_read = strongest_read;
    for (std::size_t k = 1; k < fit.rings.size() && all_read; ++k) all_read = same_ring(again.rings[k], fit.rings[k]);
    strongest_everywhere = strongest_everywhere && strongest_read;
    all_everywhere = all_everywhere && all_read;
    if (!strongest_everywhere) break;
    periods.push_back(again.rings.front().period), weights.push_back(again.rings.front().weight);
    lifetimes.push_back(again.rings.front().lifetime), weights_all.push_back(again.summed_weight());
  }
  // psi's groups overlap in time (an origin's lags reach 3 groups on), so the pseudo-values are
  // a correlated series: correlated_jackknife counts that, as for the diffusion's MSD
  const bool errors = strongest_everywhere && replicates.size() >= 4;
  const bool errors_all = errors && all_everywhere;
  const Ring& strongest = fit.rings.front();
  const MeanError w = errors ? correlated_jackknife(strongest.weight, weights) : MeanError{};
  auto stderr_of = [&](bool have, double estimate, const std::vector<double>& loo) -> nlohmann::json {
    return have ? or_null(correlated_jackknife(estimate, loo).stderr_) : nlohmann::json(nullptr);
  };
  nlohmann::json listed = nlohmann::json::array();
  for (const Ring& r : fit.rings)
    listed.push_back({{"period", r.period}, {"weight", r.weight}, {"lifetime", r.lifetime}});
  const double fit_to = static_cast<double>(fit.lags - 1) * dt;
  // a ring is significant when its weight is kSignificantRinging of its errors above zero
  out["found"] = true;
  out["significant"] =
      errors ? nlohmann::json(strongest.weight > kSignificantRinging * w.stderr_) : nlohmann::json(nullptr);
  out["period"] = strongest.period;
  out["period_stderr"] = stderr_of(errors, strongest.period, periods);
  out["weight"] = strongest.weight;
  out["weight_stderr"] = errors ? or_null(w.stderr_) : nlohmann::json(nullptr);
  out["weight_n_eff"] = errors ? nlohmann::json(w.n_effective) : nlohmann::json(nullptr);
  out["lifetime"] = strongest.lifetime;
  out["lifetime_stderr"] = stderr_of(errors, strongest.lifetime, lifetimes);
  out["quality"] = strongest.quality();
  out["sine"] = strongest.sine;
  out["fit_to"] = fit_to;
  out["window_short"] = fit.window_short(dt);
  out["rms"] = fit.rms;
  out["weight_all_peaks"] = fit.summed_weight();
  out["weight_all_peaks_stderr"] = stderr_of(errors_all, fit.summed_weight(), weights_all);
  out["peaks"] = listed;
  return out;
}

}  // namespace grainflow
