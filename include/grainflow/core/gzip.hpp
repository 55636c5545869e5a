#pragma once
// Whole-buffer gzip (RFC 1952, zlib's deflate) for files that are written and read whole:
// checkpoints. gzip rather than raw deflate so that `zcat` opens them for inspection.
#include <cstdint>
#include <vector>

namespace grainflow {

// level: 1 (fastest) to 9 (smallest)
std::vector<std::uint8_t> gzip_compress(const std::vector<std::uint8_t>& bytes, int level);
// throws std::runtime_error on a truncated or corrupt stream or bytes after it, std::bad_alloc
// when zlib lacks memory
std::vector<std::uint8_t> gzip_decompress(const std::vector<std::uint8_t>& gz);
// the two magic bytes of RFC 1952 section 2.3.1 (no CBOR map or JSON text starts with them)
bool is_gzip(const std::vector<std::uint8_t>& bytes);

}  // namespace grainflow
