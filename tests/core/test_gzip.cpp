// gzip round trip on compressible and incompressible bytes, the magic test, and a truncated or
// corrupted stream, or one with bytes after it, refused rather than read as something else.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "grainflow/core/gzip.hpp"

using namespace grainflow;

namespace {
std::vector<std::uint8_t> random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  return b;
}
}  // namespace

TEST(Gzip, RoundTripsEmptyRepetitiveAndRandomBytes) {
  std::vector<std::uint8_t> repetitive(3'000'000);
  for (std::size_t i = 0; i < repetitive.size(); ++i) repetitive[i] = static_cast<std::uint8_t>(i % 7);
  for (const auto& bytes : {std::vector<std::uint8_t>{}, repetitive, random_bytes(2'500'000, 1)}) {
    for (int level : {1, 9}) {
      const auto gz = gzip_compress(bytes, level);
      EXPECT_TRUE(is_gzip(gz));
      EXPECT_EQ(gzip_decompress(gz), bytes) << bytes.size() << " bytes at level " << level;
    }
  }
  EXPECT_LT(gzip_compress(repetitive, 1).size(), repetitive.size() / 50);
  // random bytes do not compress: deflate's stored blocks add a few bytes a 64 kB block
  EXPECT_LT(gzip_compress(random_bytes(2'500'000, 2), 1).size(), 2'500'000 * 1.01);
}

TEST(Gzip, TheMagicTellsGzipFromCbor) {
  EXPECT_TRUE(is_gzip(gzip_compress({1, 2, 3}, 1)));
  EXPECT_FALSE(is_gzip({0xa9, 0x63}));  // a CBOR map of 9 entries, as a checkpoint starts
  EXPECT_FALSE(is_gzip({0x1f}));
  EXPECT_FALSE(is_gzip({}));
}

TEST(Gzip, ATruncatedOrCorruptedStreamIsRefused) {
  const auto bytes = random_bytes(200'000, 3);
  auto gz = gzip_compress(bytes, 1);
  const std::vector<std::uint8_t> truncated(gz.begin(), gz.begin() + static_cast<std::ptrdiff_t>(gz.size() / 2));
  EXPECT_THROW(gzip_decompress(truncated), std::runtime_error);
  std::vector<std::uint8_t> extra = gz;
  extra.push_back(0);
  EXPECT_THROW(gzip_decompress(extra), std::runtime_error) << "a byte after the stream";
  const std::vector<std::uint8_t> no_trailer(gz.begin(), gz.end() - 4);  // cut inside the trailer
  EXPECT_THROW(gzip_decompress(no_trailer), std::runtime_error);
  gz[gz.size() - 6] ^= 0xff;  // the CRC-32 of the trailer
  EXPECT_THROW(gzip_decompress(gz), std::runtime_error);
  EXPECT_THROW(gzip_compress(bytes, 0), std::invalid_argument);
}
