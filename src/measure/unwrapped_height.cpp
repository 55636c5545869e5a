#include "grainflow/measure/unwrapped_height.hpp"

#include <cmath>

namespace grainflow {

void UnwrappedHeight::add(const std::uint32_t* id, const double* y, std::size_t n, double ly, int threads) {
  // each grain's own sums: slots of different ids, so any split gives the same bits
  const auto grains = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long k = 0; k < grains; ++k) {
    const double eta = y[k] / ly;
    if (have_previous_) {
      double d = eta - eta_prev_[id[k]];
      d -= std::nearbyint(d);  // the minimum image: a crossing of the boundary
      Y_[id[k]] += d * 0.5 * (ly + ly_prev_);
    }
    eta_prev_[id[k]] = eta;
  }
  ly_prev_ = ly;
  have_previous_ = true;
}

nlohmann::json UnwrappedHeight::state() const {
  return {{"have_previous", have_previous_}, {"ly_prev", ly_prev_}, {"eta_prev", eta_prev_}, {"Y", Y_}};
}

void UnwrappedHeight::restore(const nlohmann::json& j) {
  have_previous_ = j.at("have_previous").get<bool>();
  ly_prev_ = j.at("ly_prev").get<double>();
  eta_prev_ = j.at("eta_prev").get<std::vector<double>>();
  Y_ = j.at("Y").get<std::vector<double>>();
}

}  // namespace grainflow
