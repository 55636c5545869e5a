#pragma once
// Standard error of the mean of a time-correlated series by blocking (Flyvbjerg & Petersen
// 1989, J. Chem. Phys. 91, 461): average neighbouring pairs repeatedly; the naive error of
// the blocked series grows until the blocks are longer than the correlation time, then
// stays on a plateau. We take the first level whose estimate is not exceeded by any later
// level by more than that later level's own uncertainty, among levels with >= 8 blocks.
#include <cstddef>
#include <vector>

namespace grainflow {

struct BlockEstimate {
  double mean = 0.0;
  double stderr_ = 0.0;      // standard error of the mean
  double n_effective = 0.0;  // variance / stderr^2: effectively independent samples
  int level = 0;             // blocking level used (blocks of 2^level samples)
  std::size_t samples = 0;
};

BlockEstimate block_average(const std::vector<double>& series);

}  // namespace grainflow
