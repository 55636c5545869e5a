#include "grainflow/run/steady_window.hpp"

#include <algorithm>

#include "grainflow/measure/steady_state.hpp"

namespace grainflow {

std::size_t steady_start(const SeriesLookup& all) {
  std::size_t cut = 0;
  for (const char* name : kSteadySeries) cut = std::max(cut, mser_truncation(all.series(name)));
  // a tiled packing's copies must have come apart first (sim/tiled_packing.hpp): the window
  // starts no earlier than their correlation's first sample below kTileApart
  if (all.has_series(kTileSeries)) {
    // copies that never came apart leave no steady window (result_warning says why)
    cut = std::max(cut, first_sample_apart(all.series(kTileSeries)));
  }
  return cut;
}

std::size_t first_sample_apart(const std::vector<double>& c) {
  return static_cast<std::size_t>(std::find_if(c.begin(), c.end(), [](double v) { return v < kTileApart; }) -
                                  c.begin());
}

nlohmann::json drift_test(const SeriesLookup& all, std::size_t first) {
  nlohmann::json series = nlohmann::json::object();
  bool stationary = true;
  for (const char* name : kSteadySeries) {
    const HalfComparison c = compare_halves(all.series(name), first);
    series[name] = {{"first_half", c.first}, {"second_half", c.second}, {"z", c.z}};
    stationary = stationary && c.z < kDriftZ;
  }
  return {{"stationary", stationary}, {"threshold_z", kDriftZ}, {"halves", series}};
}

}  // namespace grainflow
