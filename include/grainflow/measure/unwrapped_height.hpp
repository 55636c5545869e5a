#pragma once
// Each grain's own y displacement, unwrapped across the periodic boundary of a cell whose
// height L_y changes (the height control's affine rescale of y). Between two samples a grain
// moves by the change of its scaled height eta = y / L_y over the minimum image (a crossing
// changes eta by about -1 or +1: that part is dropped), times the mean height over the interval.
// The rescale moves every eta by nothing, so it is not counted; the Lees-Edwards shift moves x
// alone. Exact when grains move less than L_y / 2 between samples.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace grainflow {

class UnwrappedHeight {
 public:
  explicit UnwrappedHeight(std::size_t grains) : eta_prev_(grains, 0.0), Y_(grains, 0.0) {}
  // one sample: heights y[k] of the grains with identities id[k], in a cell of height ly
  void add(const std::uint32_t* id, const double* y, std::size_t n, double ly, int threads = 1);
  // each grain's displacement since the first sample, by identity [length]
  const std::vector<double>& displacement() const { return Y_; }

  nlohmann::json state() const;
  void restore(const nlohmann::json& j);

 private:
  bool have_previous_ = false;
  double ly_prev_ = 0.0;
  std::vector<double> eta_prev_, Y_;
};

}  // namespace grainflow
