#include "grainflow/run/run_checkpoint.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "grainflow/core/gzip.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/core/packed_arrays.hpp"
#include "grainflow/core/version.hpp"
#include "grainflow/run/observable_estimate.hpp"
#include "grainflow/sim/state_io.hpp"

namespace grainflow {

nlohmann::json checkpoint_key(const ShearRunSpec& spec, const char* format) {
  return {{"format", format}, {"version", kVersion}, {"parameters", run_parameters(spec)}};
}

namespace {
InputError not_readable(const std::string& path, const std::string& why) {
  return InputError("checkpoint", path + " is not a readable checkpoint (" + why + "); delete it to start the run afresh");
}
}  // namespace

nlohmann::json read_checkpoint_file(const std::string& path) {
  try {
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes(std::istreambuf_iterator<char>(in), {});
    // checkpoints before the compressed form are plain CBOR, and still resume
    if (is_gzip(bytes)) bytes = gzip_decompress(bytes);
    nlohmann::json cp = nlohmann::json::from_cbor(bytes);
    unpack_double_arrays(cp);
    return cp;
  } catch (const nlohmann::json::exception& e) {
    throw not_readable(path, e.what());
  } catch (const std::runtime_error& e) {  // gzip's or the packed arrays'; not a lack of memory
    throw not_readable(path, e.what());
  }
}

std::optional<nlohmann::json> read_checkpoint(const ShearRunSpec& spec) {
  if (spec.checkpoint.empty() || !std::filesystem::exists(spec.checkpoint)) return std::nullopt;
  nlohmann::json cp = read_checkpoint_file(spec.checkpoint);
  const nlohmann::json key = cp.value("key", nlohmann::json());
  if (key == checkpoint_key(spec, kCheckpointFormatV1)) {
    cp["measurement"] = measurement_state_from_v1(cp.at("measurement"));
    cp["key"] = checkpoint_key(spec);
  } else if (key != checkpoint_key(spec)) {
    throw InputError("checkpoint", spec.checkpoint + " was written by another version or for other parameters (" +
                                       key.dump() + "); delete it to start afresh");
  }
  return cp;
}

void write_checkpoint(const std::string& path, nlohmann::json checkpoint) {
  pack_double_arrays(checkpoint);
  const std::vector<std::uint8_t> bytes = gzip_compress(nlohmann::json::to_cbor(checkpoint), kCheckpointGzipLevel);
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()), "checkpoint");
}

nlohmann::json measurement_state_from_v1(const nlohmann::json& old) {
  const nlohmann::json& s = old.at("series");
  const std::size_t samples = s.at("strain").size();
  auto pick = [&](std::initializer_list<const char*> keys) {
    nlohmann::json out = nlohmann::json::object();
    for (const char* k : keys) out[k] = series_or_untaken(s, k, samples);
    return out;
  };
  auto chunks_of = [&](std::initializer_list<const char*> keys) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& c : old.at("chunks")) {
      nlohmann::json one = nlohmann::json::object();
      for (const char* k : keys) one[k] = c.at(k);
      out.push_back(one);
    }
    return out;
  };
  const double untaken = std::nan("");
  nlohmann::json parts;
  parts["stress_structure"] = {
      {"steps_seen", old.at("steps_seen")},
      {"strain0", old.at("strain0")},
      {"series", pick({"strain", "syy", "sxy", "sxx", "mu", "phi", "z", "slide", "ly", "w", "w_excess"})},
      {"acc", old.at("acc")},
      // without the weights, the sample in progress is not taken either
      {"acc_w", old.contains("acc_w") ? old.at("acc_w") : nlohmann::json{untaken, untaken}},
      {"acc_steps", old.at("acc_steps")}};
  parts["contact_forces"] = {{"series", pick({"F", "F_abs", "mean_abs_fy"})}, {"chunks", chunks_of({"abs_fy"})}};
  parts["velocities_accelerations"] = {{"series", pick({"dv", "A", "T"})}, {"chunks", chunks_of({"vy", "ay"})}};
  parts["definition_readings"] = {{"series", pick({"F_once", "F_magnitude", "F_normal", "dv_local"})}};
  parts["persistence"] = {{"psi", old.at("psi")}};
  parts["profile_layers"] = {{"samples", samples},
                             {"chunks", chunks_of({"profile"})},
                             {"layer_sxy", old.value("layer_sxy", std::vector<double>{})}};
  return {{"steps_seen", old.at("steps_seen")},
          {"sample_step", old.at("sample_step")},
          {"wall", old.at("wall")},
          {"parts", parts}};
}

}  // namespace grainflow
