// The tiled copies' memory (run/tile_memory.hpp): a tiled run's steady window starts no earlier
// than its copies came apart, and the record says when that was.
#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <string>

#include "grainflow/run/shear_run.hpp"
#include "grainflow/run/steady_window.hpp"

using namespace grainflow;

namespace {
struct Lookup : SeriesLookup {
  std::map<std::string, std::vector<double>, std::less<>> all;
  const std::vector<double>& series(std::string_view name) const override {
    const auto it = all.find(name);
    if (it == all.end()) throw std::out_of_range(std::string(name));
    return it->second;
  }
  bool has_series(std::string_view name) const override { return all.find(name) != all.end(); }
};
}  // namespace

TEST(TileMemory, TheSteadyWindowStartsOnceTheCopiesAreApart) {
  Lookup l;
  for (const char* name : kSteadySeries) {
    std::vector<double> flat(100);
    for (std::size_t k = 0; k < flat.size(); ++k)
      flat[k] = 1.0 + 0.01 * (static_cast<double>((k * 7919) % 13) - 6.0);  // steady from 0
    l.all[name] = flat;
  }
  const std::size_t untiled = steady_start(l);
  EXPECT_LT(untiled, 10u);
  std::vector<double> c(100, 0.0);
  for (std::size_t k = 0; k < 30; ++k) c[k] = 1.0 - static_cast<double>(k) / 28.0;  // below 0.2 from sample 23
  l.all[kTileSeries] = c;
  EXPECT_EQ(steady_start(l), std::max<std::size_t>(untiled, 23u));
  l.all[kTileSeries] = std::vector<double>(100, 0.9);  // copies never apart: no steady window
  EXPECT_EQ(steady_start(l), 100u);
  const nlohmann::json never = {{"tile_memory", {{"apart_threshold", kTileApart}, {"first_sample_apart", nullptr}}}};
  EXPECT_NE(result_warning(never).find("never came apart"), std::string::npos) << result_warning(never);
  const nlohmann::json apart = {{"tile_memory", {{"apart_threshold", kTileApart}, {"first_sample_apart", 12}}}};
  EXPECT_EQ(result_warning(apart).find("never came apart"), std::string::npos);
}

TEST(TileMemory, ATiledRunsRecordSaysWhenItsCopiesCameApart) {
  ShearRunSpec s;
  s.n = 1600;
  s.tiles = 2;
  s.inertial_number = 0.1;
  s.strain = 2.0;
  s.seed = 3;
  const nlohmann::json r = run_shear(s);
  const nlohmann::json& t = r.at("tile_memory");
  EXPECT_EQ(t.at("tiles"), 2);
  ASSERT_FALSE(t.at("first_sample_apart").is_null());
  EXPECT_GE(r.at("steady_state").at("start_sample").get<std::size_t>(), t.at("first_sample_apart").get<std::size_t>());
  EXPECT_LT(std::fabs(t.at("window_mean").at("value").get<double>()), 0.1);
  EXPECT_EQ(r.at("series").at(kTileSeries).size(), t.at("samples").get<std::size_t>());
  s.tiles = 1;
  s.strain = 0.2;
  EXPECT_FALSE(run_shear(s).contains("tile_memory"));
}
