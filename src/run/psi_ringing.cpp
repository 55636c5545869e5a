#include "grainflow/run/psi_ringing.hpp"

#include <algorithm>

#include "grainflow/measure/mean_error.hpp"
#include "grainflow/run/observable_estimate.hpp"

namespace grainflow {

std::vector<SpectralPeak> psi_oscillations(const std::vector<double>& psi, double dt) {
  const double longest = dt * static_cast<double>(psi.size() > 0 ? psi.size() - 1 : 0);
  std::vector<SpectralPeak> peaks = oscillations(psi, dt, 4.0 * dt, 0.5 * longest);
  std::erase_if(peaks, [](const SpectralPeak& p) { return p.weight < kRingingPeakWeight; });
  return peaks;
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
  const std::vector<SpectralPeak> peaks = psi_oscillations(whole, dt);
  if (peaks.empty()) return {{"found", false}};
  const double weight_all = summed_weight(peaks);
  nlohmann::json listed = nlohmann::json::array();
  for (const SpectralPeak& p : peaks) listed.push_back({{"period", p.period}, {"weight", p.weight}});
  // each of the whole's peaks read again in every replicate, inside its band
  std::vector<double> periods, weights, weights_all;
  bool every_replicate = true;
  for (std::vector<double>& r : replicates) {
    r.resize(lags);
    double sum = 0.0;
    for (std::size_t k = 0; k < peaks.size(); ++k) {
      const SpectralPeak p = oscillation_near(r, dt, peaks[k]);
      sum += p.found ? p.weight : 0.0;  // a weak peak a replicate lacks counts as none
      if (k == 0) {
        every_replicate = every_replicate && p.found;  // the strongest's errors need it in every one
        periods.push_back(p.period), weights.push_back(p.weight);
      }
    }
    weights_all.push_back(sum);
  }
  // psi's groups overlap in time (an origin's lags reach 3 groups on), so the pseudo-values are
  // a correlated series: correlated_jackknife counts that, as for the diffusion's MSD
  const bool errors = every_replicate && replicates.size() >= 4;
  const SpectralPeak& strongest = peaks.front();
  const MeanError w = errors ? correlated_jackknife(strongest.weight, weights) : MeanError{};
  auto stderr_of = [&](double estimate, const std::vector<double>& loo) -> nlohmann::json {
    return errors ? or_null(correlated_jackknife(estimate, loo).stderr_) : nlohmann::json(nullptr);
  };
  return {{"found", true},
          // a peak whose weight is not 3 of its errors above zero is the spectrum's noise
          {"significant", errors ? nlohmann::json(strongest.weight > kSignificantRinging * w.stderr_) : nlohmann::json(nullptr)},
          {"period", strongest.period},
          {"period_stderr", stderr_of(strongest.period, periods)},
          {"weight", strongest.weight},
          {"weight_stderr", errors ? or_null(w.stderr_) : nlohmann::json(nullptr)},
          {"weight_n_eff", errors ? nlohmann::json(w.n_effective) : nlohmann::json(nullptr)},
          {"band", {strongest.band_low_period, strongest.band_high_period}},
          {"band_clipped", strongest.band_clipped},
          {"weight_all_peaks", weight_all},
          {"weight_all_peaks_stderr", stderr_of(weight_all, weights_all)},
          {"peaks", listed},
          {"method", "peaks of psi's cosine transform (Hann-tapered) between 4 lags and half the longest lag, each "
                     "of weight at least 0.01; weight: a peak's share of psi(0), a Lorentzian's height above a "
                     "straight baseline times its half width; period and weight of the strongest; errors by the "
                     "delete-one-group jackknife over the origin groups, their overlap in time counted"}};
}

}  // namespace grainflow
