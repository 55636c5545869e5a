#include "grainflow/core/gzip.hpp"

#include <zlib.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace grainflow {

namespace {

constexpr int kGzipWindowBits = 15 + 16;  // zlib: 2^15 window, +16 for the gzip wrapper
constexpr std::size_t kChunk = std::size_t{1} << 20;

// zlib counts in uInt: feed it in pieces no larger than that
uInt piece(std::size_t left) { return static_cast<uInt>(std::min<std::size_t>(left, std::numeric_limits<uInt>::max())); }

}  // namespace

std::vector<std::uint8_t> gzip_compress(const std::vector<std::uint8_t>& bytes, int level) {
  if (level < 1 || level > 9) throw std::invalid_argument("gzip level must be in [1, 9], got " + std::to_string(level));
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, kGzipWindowBits, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("gzip: deflateInit2 failed");
  std::vector<std::uint8_t> out(deflateBound(&z, static_cast<uLong>(bytes.size())) + 64);
  z.next_in = const_cast<Bytef*>(bytes.data());
  std::size_t in_left = bytes.size(), done = 0;
  int rc = Z_OK;
  do {
    if (done == out.size()) out.resize(out.size() + kChunk);
    z.next_out = out.data() + done;
    z.avail_out = piece(out.size() - done);
    const uInt in_now = piece(in_left);
    z.avail_in = in_now;
    rc = deflate(&z, in_now == in_left ? Z_FINISH : Z_NO_FLUSH);
    in_left -= in_now - z.avail_in;
    done = static_cast<std::size_t>(z.next_out - out.data());
  } while (rc != Z_STREAM_END && rc != Z_STREAM_ERROR);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("gzip: deflate failed");
  out.resize(done);
  return out;
}

std::vector<std::uint8_t> gzip_decompress(const std::vector<std::uint8_t>& gz) {
  z_stream z{};
  if (inflateInit2(&z, kGzipWindowBits) != Z_OK) throw std::runtime_error("gzip: inflateInit2 failed");
  std::vector<std::uint8_t> out;
  out.reserve(gz.size() * 2);
  z.next_in = const_cast<Bytef*>(gz.data());
  std::size_t in_left = gz.size(), done = 0;
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    if (done == out.size()) out.resize(out.size() + std::max(kChunk, out.size() / 2));
    z.next_out = out.data() + done;
    z.avail_out = piece(out.size() - done);
    const uInt in_now = piece(in_left);
    z.avail_in = in_now;
    rc = inflate(&z, Z_NO_FLUSH);
    in_left -= in_now - z.avail_in;
    done = static_cast<std::size_t>(z.next_out - out.data());
    // no progress with room left to write: the input ran out before the stream's end
    const bool stuck = rc == Z_BUF_ERROR && z.avail_out != 0;
    if ((rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) || stuck) {
      inflateEnd(&z);
      throw std::runtime_error(stuck ? "gzip: the stream is truncated" : "gzip: the stream is corrupt");
    }
  }
  inflateEnd(&z);
  out.resize(done);
  return out;
}

bool is_gzip(const std::vector<std::uint8_t>& bytes) { return bytes.size() >= 2 && bytes[0] == 0x1f && bytes[1] == 0x8b; }

}  // namespace grainflow
