#pragma once
// The bi-periodic cell with Lees-Edwards images in y (Lees & Edwards 1972, J. Phys. C 5, 1921).
// The image of a point (x, y) one cell up is (x + shift, y + Ly) and moves faster by the
// velocity jump gammadot Ly along x. The shift is kept wrapped in [0, Lx) and advanced by
// increments, so its precision does not degrade however many times the cell has been sheared.
#include <cmath>

namespace grainflow {

struct ImageDisplacement {
  double dx, dy;  // minimum-image vector r_j - r_i [d]
  double k;       // image of j used: j is taken at (x_j + k shift, y_j + k Ly); an integer,
                  // kept as a double: the pair loop stores it without a conversion
};

class LeesEdwardsBox {
 public:
  LeesEdwardsBox() = default;
  LeesEdwardsBox(double lx, double ly, double shear_rate)
      : lx_(lx), ly_(ly), inv_lx_(1.0 / lx), inv_ly_(1.0 / ly), shear_rate_(shear_rate) {}

  double lx() const { return lx_; }
  double ly() const { return ly_; }
  double area() const { return lx_ * ly_; }
  double shear_rate() const { return shear_rate_; }
  double shift() const { return shift_; }
  // image velocity jump along x between neighbouring cells in y [d/t_i]
  double velocity_jump() const { return shear_rate_ * ly_; }

  void set_shear_rate(double gd) { shear_rate_ = gd; }
  void set_shift(double s) { shift_ = wrap_x(s); }
  void set_lengths(double lx, double ly) {
    lx_ = lx;
    ly_ = ly;
    inv_lx_ = 1.0 / lx;
    inv_ly_ = 1.0 / ly;
    shift_ = wrap_x(shift_);
  }

  // d(shift)/dt = gammadot Ly: advance by one step of the current height.
  void advance_shift(double dt) { shift_ = wrap_x(shift_ + shear_rate_ * ly_ * dt); }

  double wrap_x(double x) const {
    double w = x - lx_ * std::floor(x / lx_);
    return w >= lx_ ? w - lx_ : w;  // floor rounding can leave w == lx
  }

  // Minimum image of r_j - r_i, with the image index it used.
  ImageDisplacement minimum_image(double dx, double dy) const {
    // multiplications by the cached inverses: this runs for every pair at every step
    const double kd = -std::nearbyint(dy * inv_ly_);
    dy += kd * ly_;
    dx += kd * shift_;
    dx -= lx_ * std::nearbyint(dx * inv_lx_);
    return {dx, dy, kd};
  }

  // Velocity of image k of a particle moving at vx: vx + k gammadot Ly.
  double image_vx(double vx, double k) const { return vx + k * velocity_jump(); }

  // 0 <= x < Lx and 0 <= y < Ly: exactly where wrap() changes nothing. Written without
  // short-circuits so that a loop over grains vectorises; a NaN coordinate is outside.
  bool contains(double x, double y) const {
    return static_cast<bool>(static_cast<int>(x >= 0.0) & static_cast<int>(x < lx_) & static_cast<int>(y >= 0.0) &
                             static_cast<int>(y < ly_));
  }

  // Bring a particle back into the cell. Crossing y changes x by the shift and vx by the
  // jump, so that the particle continues as its own image (positions and lab velocities).
  void wrap(double& x, double& y, double& vx) const {
    if (y >= ly_ || y < 0.0) {
      double k = std::floor(y / ly_);
      y -= k * ly_;
      if (y >= ly_) {  // -tiny + Ly rounds to Ly: that point is one more cell up
        y -= ly_;
        k += 1.0;
      }
      x -= k * shift_;
      vx -= k * velocity_jump();
    }
    if (x >= lx_ || x < 0.0) x = wrap_x(x);
  }

 private:
  double lx_ = 1.0, ly_ = 1.0;
  double inv_lx_ = 1.0, inv_ly_ = 1.0;
  double shear_rate_ = 0.0;
  double shift_ = 0.0;  // [0, Lx)
};

}  // namespace grainflow
