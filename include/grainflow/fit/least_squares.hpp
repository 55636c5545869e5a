#pragma once
// Weighted linear least squares y = X beta with known standard errors of y (Eigen), the
// parameter covariance, 95% intervals (Student t for the degrees of freedom left), and a
// bootstrap over the data points as a check. Power laws are fitted in logarithms.
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace grainflow {

struct LinearFit {
  Eigen::VectorXd beta;
  Eigen::MatrixXd covariance;  // scaled by the reduced chi^2 when that exceeds 1 (Birge ratio)
  double chi2 = 0.0;
  int dof = 0;
  double reduced_chi2() const { return dof > 0 ? chi2 / dof : 0.0; }
  double ci95_halfwidth(int k) const;
  bool ok = false;
};

// rows of X are points; sigma are the standard errors of y (all > 0)
LinearFit weighted_least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma);

// percentile bootstrap over points: the 2.5% and 97.5% quantiles of each parameter
struct BootstrapInterval {
  std::vector<double> low, high;
  int resamples = 0;
};
BootstrapInterval bootstrap(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma,
                            int resamples, std::uint64_t seed);

// two-sided 95% quantile of Student's t with `dof` degrees of freedom
double student_t95(int dof);

}  // namespace grainflow
