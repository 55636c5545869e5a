#pragma once
// Where the steady state starts, and whether the window after it is stationary: read from the
// measurement parts' series by name, apart from the parts themselves.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

#include "grainflow/run/measurement_part.hpp"

namespace grainflow {

// the series the start of the steady state and the drift test are judged on
inline constexpr const char* kSteadySeries[] = {"sigma_yy_over_P", "phi", "F", "dv_over_gd"};

// the tiled packing's copies' correlation (run/tile_memory.hpp), and the value below which
// they count as apart: at 0.2 the copies share a fifth of their motion, and the fast decay by
// the flow's chaos is over (tests/sim/test_tiled_packing.cpp); copies a tile apart in a cell
// that rings share its wave, which this reads too, so it is not held lower
inline constexpr const char* kTileSeries = "tile_copy_correlation";
inline constexpr double kTileApart = 0.2;
// the first sample of the copies' correlation `c` below kTileApart (c.size() if none)
std::size_t first_sample_apart(const std::vector<double>& c);

// the first steady force sample: the latest MSER truncation of the four series (White 1997),
// and in a tiled run no earlier than the copies' correlation first falls below kTileApart (if it
// never does, past the last sample: the run has no steady window)
std::size_t steady_start(const SeriesLookup& all);

// the halves of the window from `first` compared, for each of the four series, and whether
// every one is stationary (z below kDriftZ)
nlohmann::json drift_test(const SeriesLookup& all, std::size_t first);

}  // namespace grainflow
