#include "grainflow/core/gzip.hpp"

#include <zlib.h>

#include <algorithm>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

namespace grainflow {

namespace {

constexpr int kGzipWindowBits = 15 + 16;  // zlib: 2^15 window, +16 for the gzip wrapper
constexpr std::size_t kChunk = std::size_t{1} << 20;

// zlib counts in uInt: feed it in pieces no larger than that
uInt piece(std::size_t left) { return static_cast<uInt>(std::min<std::size_t>(left, std::numeric_limits<uInt>::max())); }

// zlib's stream state, released on every path out (a vector's growth may throw)
struct Deflater {
  z_stream z{};
  explicit Deflater(int level) {
    if (deflateInit2(&z, level, Z_DEFLATED, kGzipWindowBits, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::bad_alloc();
  }
  ~Deflater() { deflateEnd(&z); }
};
struct Inflater {
  z_stream z{};
  Inflater() {
    if (inflateInit2(&z, kGzipWindowBits) != Z_OK) throw std::bad_alloc();
  }
  ~Inflater() { inflateEnd(&z); }
};

}  // namespace

std::vector<std::uint8_t> gzip_compress(const std::vector<std::uint8_t>& bytes, int level) {
  if (level < 1 || level > 9) throw std::invalid_argument("gzip level must be in [1, 9], got " + std::to_string(level));
  Deflater d(level);
  z_stream& z = d.z;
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
  if (rc != Z_STREAM_END) throw std::runtime_error("gzip: deflate failed");
  out.resize(done);
  return out;
}

std::vector<std::uint8_t> gzip_decompress(const std::vector<std::uint8_t>& gz) {
  Inflater f;
  z_stream& z = f.z;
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
    if (rc == Z_MEM_ERROR) throw std::bad_alloc();
    // no progress with room left to write: the input ran out before the stream's end
    if (rc == Z_BUF_ERROR && z.avail_out != 0) throw std::runtime_error("gzip: the stream is truncated");
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) throw std::runtime_error("gzip: the stream is corrupt");
  }
  // one member only: anything after it was not written by gzip_compress
  if (in_left != 0) throw std::runtime_error("gzip: " + std::to_string(in_left) + " bytes after the stream's end");
  out.resize(done);
  return out;
}

bool is_gzip(const std::vector<std::uint8_t>& bytes) { return bytes.size() >= 2 && bytes[0] == 0x1f && bytes[1] == 0x8b; }

}  // namespace grainflow
