#pragma once
// How long a tiled packing's copies move alike (sim/tiled_packing.hpp): their correlation at
// every force sample, and its value where the steady window starts and over the window, in
// the record's "tile_memory" block. Only in runs with tiles > 1. The flow's own correlation
// over one tile's distance is part of what it reads: copies a tile apart share the cell's
// longest waves (docs/model.md section 11, "Tiling").
#include "grainflow/run/measurement_part.hpp"
#include "grainflow/run/measurement_plan.hpp"

namespace grainflow {

class TileMemory : public MeasurementPart {
 public:
  TileMemory(const Simulation& sim, const MeasurementPlan& plan);
  const char* name() const override { return "tile_memory"; }
  std::int64_t cadence() const override { return steps_per_sample_; }
  void sample(const Simulation& sim) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& j) override;
  void report(const SteadyWindow& window, nlohmann::json& record) const override;
  NamedSeries series() const override;

 private:
  std::int64_t steps_per_sample_;
  int tiles_;
  std::vector<double> correlation_;
};

}  // namespace grainflow
