#pragma once
// Per-contact memory (the tangential spring, and the rolling spring of the rolling-resistance
// variant) keyed by the pair (i, j), i < j, stored in the
// order of a compressed-row pair list. Rebuilding the pair list carries the history over by
// key, so a contact keeps its spring across neighbour-list rebuilds and boundary crossings.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace grainflow {

struct ContactHistory {
  // tangential spring elongation xi_t [d] of each pair, signed along t = z x n(i->j)
  std::vector<double> xi;
  // rolling spring xi_r [d] of each pair (docs/model.md section 4); empty without rolling resistance
  std::vector<double> roll;

  // whether pair k holds anything to keep (a spring that is not zero)
  bool holds(std::size_t k) const { return xi[k] != 0.0 || (!roll.empty() && roll[k] != 0.0); }

  // Move the springs from the pair order (old_rows, old_cols) to (new_rows, new_cols).
  // Rows are indexed by i; each row lists partners j > i in ascending order. Pairs absent
  // from the old list start with xi = 0. Rows are independent: `threads` share them.
  void carry_over(const std::vector<std::uint32_t>& old_rows, const std::vector<std::uint32_t>& old_cols,
                  const std::vector<std::uint32_t>& new_rows, const std::vector<std::uint32_t>& new_cols,
                  int threads = 1);
};

// Springs given as (i, j, xi[, roll]) in any order, put in compressed rows over n grains
// (each pair stored with i < j; xi does not change sign when i and j swap, since the sliding
// velocity (v_i - v_j).t + omega_i r_i + omega_j r_j is symmetric in the pair; the rolling
// spring, driven by R* (omega_i - omega_j), does). `roll` is empty or as long as xi. The same
// result on any number of threads.
struct KeyedHistory {
  std::vector<std::uint32_t> rows, cols;
  ContactHistory history;
};
KeyedHistory keyed_history(std::size_t n, const std::vector<std::uint32_t>& pi, const std::vector<std::uint32_t>& pj,
                           const std::vector<double>& xi, const std::vector<double>& roll = {}, int threads = 1);

}  // namespace grainflow
