#pragma once
// A run's checkpoint: its full state between two steps, in CBOR, keyed by the checkpoint format,
// the engine's version and the run's parameters, so that only this very run resumes from it.
// Format 2 holds each measurement part's state under its name (run/measurement_set.hpp); a
// format-1 checkpoint, written before the run was split into parts, is translated on reading.
// On disk: the CBOR with its long arrays of doubles as byte planes (core/packed_arrays.hpp),
// gzipped (core/gzip.hpp); a plain CBOR file, as written before, is read too.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "grainflow/sim/shear_run_spec.hpp"

namespace grainflow {

inline constexpr const char* kCheckpointFormat = "grainflow.checkpoint/2";
inline constexpr const char* kCheckpointFormatV1 = "grainflow.checkpoint/1";

// gzip's level for checkpoints: the fastest; on a 10^4-grain run's checkpoint level 6 saved 1.4%
// more and took 1.4x as long (docs/performance.md "Checkpoints")
inline constexpr int kCheckpointGzipLevel = 1;

// {"format", "version", "parameters"}: what a checkpoint must carry to resume this run
nlohmann::json checkpoint_key(const ShearRunSpec& spec, const char* format = kCheckpointFormat);

// spec.checkpoint's contents in format 2, or nothing if there is no such file; an unreadable
// file or one of another run is refused (InputError) with what to do about it
std::optional<nlohmann::json> read_checkpoint(const ShearRunSpec& spec);

// a checkpoint file's contents, compressed or not; an unreadable file is refused (InputError)
nlohmann::json read_checkpoint_file(const std::string& path);

// atomically, in the compressed form
void write_checkpoint(const std::string& path, nlohmann::json checkpoint);

// a format-1 measurement state (the single FlowMeasurement of before) as format 2's parts;
// series the old state lacks are marked not taken (NaN), as the old code marked them
nlohmann::json measurement_state_from_v1(const nlohmann::json& old);

}  // namespace grainflow
