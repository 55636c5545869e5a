// The packing a run shears (run/shear_preparation.hpp): a tiled run prepares its tile only and
// starts at rest at P with N grains; the tiling is in the record's key only when asked; a tiling
// that does not cut N into equal tiles wide enough for the list is refused by name.
#include <gtest/gtest.h>

#include <string>

#include "grainflow/core/input_error.hpp"
#include "grainflow/run/shear_preparation.hpp"
#include "grainflow/sweep/sweep_spec.hpp"

using namespace grainflow;

namespace {
std::string tiles_error(std::size_t n, int tiles) {
  ShearRunSpec s;
  s.n = n;
  s.tiles = tiles;
  try {
    s.validate();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--tiles");
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ShearPreparation, ATiledRunPreparesItsTileAndStartsAtRestAtP) {
  ShearRunSpec s;
  s.n = 1600;
  s.tiles = 2;
  s.seed = 4;
  s.inertial_number = 0.1;
  nlohmann::json prep;
  const auto sim = prepare_shear(s, prep);
  ASSERT_EQ(sim->particles().size(), 1600u);
  EXPECT_EQ(prep.at("tiles"), 2);
  EXPECT_EQ(prep.at("tile_grains"), 400);
  EXPECT_GT(prep.at("steps").get<double>(), 0.0);
  // the copies hold the tile's state: within FIRE's tolerance and the stress window's 1%
  EXPECT_LT(prep.at("rms_force_over_Pd").get<double>(), kFireForceTolerance);
  EXPECT_NEAR(prep.at("sigma_yy_over_P").get<double>(), 1.0, 0.02);
  EXPECT_NEAR(prep.at("sigma_xx_over_P").get<double>(), 1.0, 0.02);
  EXPECT_TRUE(prep.at("tile").contains("rms_force_over_Pd"));  // and the tile's own reading beside
  EXPECT_EQ(run_parameters(s).at("tiles"), 2);
  EXPECT_EQ(packing_key(s).at("tiles"), 2);
  s.tiles = 1;  // records made without the tiling keep their keys
  EXPECT_FALSE(run_parameters(s).contains("tiles"));
  EXPECT_FALSE(packing_key(s).contains("tiles"));
}

TEST(ShearPreparation, TheTilesMustCutNIntoEqualTilesWideEnoughForTheList) {
  EXPECT_EQ(tiles_error(10000, 2), "");
  EXPECT_EQ(tiles_error(10000, 10), "");
  const std::string three = tiles_error(10000, 3);
  EXPECT_NE(three.find("N = 10000"), std::string::npos) << three;
  EXPECT_NE(three.find(": 1, 2, 4, 5, 10"), std::string::npos) << three;  // the tilings that are allowed
  EXPECT_NE(three.find("(got 3)"), std::string::npos) << three;
  EXPECT_NE(tiles_error(1600, 20), "");  // tiles of 4 grains: narrower than the list's reach
  EXPECT_NE(tiles_error(1600, 0), "");
}

TEST(ShearPreparation, ATiledRunCostsTheTilesPreparationAndTheWholeCellsShear) {
  ShearRunSpec whole, tiled;
  whole.n = tiled.n = 1000000;
  tiled.tiles = 10;
  ShearRunSpec tile = whole;
  tile.n = 10000;
  EXPECT_DOUBLE_EQ(predicted_preparation_steps(tiled), predicted_preparation_steps(tile));
  EXPECT_DOUBLE_EQ(predicted_particle_steps(tiled),
                   1e4 * predicted_preparation_steps(tile) + 1e6 * predicted_shear_steps(whole));
  EXPECT_LT(predicted_particle_steps(tiled), predicted_particle_steps(whole));
  const SweepSpec sweep = parse_sweep(
      nlohmann::json::parse(R"({"name": "t", "points": [{"I": 0.1, "K": 1e-3}], "run": {"N": 4000, "tiles": 2}})"),
      "t");
  EXPECT_EQ(sweep.jobs.at(0).spec.tiles, 2);
  EXPECT_THROW(
      parse_sweep(nlohmann::json::parse(R"({"name": "t", "points": [{"I": 0.1, "K": 1e-3}], "run": {"tiles": 1.5}})"),
                  "t"),
      InputError);
}
