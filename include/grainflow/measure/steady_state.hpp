#pragma once
// Where does the steady state begin? MSER (White 1997, Simulation 69, 323): the truncation d
// that minimises the squared standard error of the remaining mean, sum_{k>=d}(x_k - m_d)^2 /
// (n - d)^2, searched over the first half of the series. Measured on the run itself.
#include <cstddef>
#include <vector>

namespace grainflow {

std::size_t mser_truncation(const std::vector<double>& series);

}  // namespace grainflow
