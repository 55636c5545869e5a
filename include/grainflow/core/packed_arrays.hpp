#pragma once
// Long arrays of doubles inside a JSON tree, stored as raw bytes for binary formats (CBOR).
// CBOR spends 9 bytes on a double and a general compressor finds little in them; stored as
// byte planes (every value's byte 0, then every value's byte 1, ...) the sign and exponent
// bytes lie together and compress well, and the values come back bit for bit (NaN payloads,
// -0.0 and denormals included). Used by checkpoints (run/run_checkpoint.hpp).
#include <cstddef>
#include <nlohmann/json.hpp>

namespace grainflow {

// the key of the one-member object that replaces a packed array
inline constexpr const char* kPackedDoublesKey = "f64_byte_planes";

// Replaces, in place, every array of at least `min_length` elements that are all floating-point
// numbers by {kPackedDoublesKey: binary}. Other arrays (integers, mixed, short) stay as they are.
void pack_double_arrays(nlohmann::json& j, std::size_t min_length = 64);
// The inverse: every {kPackedDoublesKey: binary} becomes its array of doubles again. Throws
// std::runtime_error if a packed array's length is not a whole number of doubles.
void unpack_double_arrays(nlohmann::json& j);

}  // namespace grainflow
