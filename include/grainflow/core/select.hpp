#pragma once
// c ? a : b without a branch. Compilers often turn a ternary on doubles back into a jump; in a
// pair loop whose condition (touching, sliding) is random that jump mispredicts and flushes the
// pipeline. Bit masks leave nothing to predict and return a or b bit for bit.
#include <bit>
#include <cstdint>

namespace grainflow {

inline double select(bool c, double a, double b) {
  const std::uint64_t m = -static_cast<std::uint64_t>(c);  // all ones if c
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & m) | (std::bit_cast<std::uint64_t>(b) & ~m));
}

}  // namespace grainflow
