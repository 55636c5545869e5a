#include "grainflow/run/tile_memory.hpp"

#include <algorithm>
#include <cmath>

#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/run/steady_window.hpp"
#include "grainflow/sim/tiled_packing.hpp"

namespace grainflow {

TileMemory::TileMemory(const Simulation&, const MeasurementPlan& plan)
    : steps_per_sample_(plan.steps_per_sample), tiles_(plan.tiles) {}

void TileMemory::sample(const Simulation& sim) {
  correlation_.push_back(tile_copy_correlation(sim.particles(), sim.box(), tiles_));
}

void TileMemory::report(const SteadyWindow& window, nlohmann::json& record) const {
  nlohmann::json& out = record["tile_memory"];
  out["tiles"] = tiles_;
  out["samples"] = correlation_.size();
  // how long the copies moved alike: the first force sample below kTileApart, where the steady
  // window may start (run/steady_window.hpp); null if they never came apart
  const std::size_t apart = first_sample_apart(correlation_);
  out["apart_threshold"] = kTileApart;
  out["first_sample_apart"] = apart == correlation_.size() ? nlohmann::json(nullptr) : nlohmann::json(apart);
  if (window.first >= correlation_.size()) return;
  double largest = 0.0;
  for (std::size_t k = window.first; k < correlation_.size(); ++k)
    largest = std::max(largest, std::fabs(correlation_[k]));
  out["at_steady_start"] = correlation_[window.first];
  out["largest_in_window"] = largest;
  // over the window, with the error of docs/error-bars.md: the copies' lasting likeness, if any
  out["window_mean"] = estimate(correlation_, window.first);
}

NamedSeries TileMemory::series() const { return {{kTileSeries, &correlation_}}; }

nlohmann::json TileMemory::state() const { return {{"tiles", tiles_}, {"correlation", correlation_}}; }

void TileMemory::restore(const nlohmann::json& j) { correlation_ = j.at("correlation").get<std::vector<double>>(); }

}  // namespace grainflow
