#include "grainflow/core/packed_arrays.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace grainflow {

namespace {

static_assert(std::endian::native == std::endian::little, "packed arrays are stored as little-endian doubles");
constexpr std::size_t kBytes = sizeof(double);

bool all_doubles(const nlohmann::json& a) {
  return std::all_of(a.begin(), a.end(), [](const nlohmann::json& x) { return x.is_number_float(); });
}

bool is_packed(const nlohmann::json& j) {
  return j.is_object() && j.size() == 1 && j.begin().key() == kPackedDoublesKey && j.begin()->is_binary();
}

nlohmann::json planes_of(const nlohmann::json& a) {
  const std::size_t n = a.size();
  std::vector<std::uint8_t> planes(n * kBytes);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = a[i].get_ref<const double&>();
    std::uint8_t b[kBytes];
    std::memcpy(b, &v, kBytes);
    for (std::size_t k = 0; k < kBytes; ++k) planes[k * n + i] = b[k];
  }
  return {{kPackedDoublesKey, nlohmann::json::binary(std::move(planes))}};
}

nlohmann::json doubles_of(const nlohmann::json::binary_t& planes) {
  if (planes.size() % kBytes != 0)
    throw std::runtime_error("a packed array of " + std::to_string(planes.size()) + " bytes is not a whole number of doubles");
  const std::size_t n = planes.size() / kBytes;
  nlohmann::json a = nlohmann::json::array();
  a.get_ref<nlohmann::json::array_t&>().reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t b[kBytes];
    for (std::size_t k = 0; k < kBytes; ++k) b[k] = planes[k * n + i];
    double v;
    std::memcpy(&v, b, kBytes);
    a.push_back(v);
  }
  return a;
}

}  // namespace

void pack_double_arrays(nlohmann::json& j, std::size_t min_length) {
  if (j.is_array() && j.size() >= std::max<std::size_t>(min_length, 1) && all_doubles(j)) {
    j = planes_of(j);
    return;
  }
  if (j.is_array() || j.is_object())
    for (nlohmann::json& child : j) pack_double_arrays(child, min_length);
}

void unpack_double_arrays(nlohmann::json& j) {
  if (is_packed(j)) {
    j = doubles_of(j.begin()->get_binary());
    return;
  }
  if (j.is_array() || j.is_object())
    for (nlohmann::json& child : j) unpack_double_arrays(child);
}

}  // namespace grainflow
