#pragma once
// A saved state (a prepared packing, later a checkpoint): grains, cell, contact springs and
// the parameters it was made with, as JSON. Files are written atomically (temporary file,
// flush, rename), so a crash never leaves a half-written state.
#include <nlohmann/json.hpp>
#include <string>

#include "grainflow/sim/simulation.hpp"

namespace grainflow {

inline constexpr const char* kStateFormat = "grainflow.state/1";

nlohmann::json state_to_json(const Simulation& sim, const nlohmann::json& made_with);

struct SavedState {
  Particles grains;
  LeesEdwardsBox box;
  double time = 0.0, strain = 0.0;
  std::int64_t steps = 0;
  nlohmann::json made_with;
  std::vector<std::uint32_t> pair_i, pair_j;
  std::vector<double> pair_xi;
  std::vector<double> pair_roll;  // the rolling variant's springs; empty without it
};

SavedState state_from_json(const nlohmann::json& j, const std::string& source);
// Put the saved springs onto the pairs of the simulation's current list (by grain ids).
void restore_history(Simulation& sim, const SavedState& s);

// Atomic text write; throws InputError(field, ...) naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text, const std::string& field);
// Fails early, before any work, if `path` cannot be created (no file is left behind).
void require_writable(const std::string& path, const std::string& field);
nlohmann::json read_json_file(const std::string& path, const std::string& field);

}  // namespace grainflow
