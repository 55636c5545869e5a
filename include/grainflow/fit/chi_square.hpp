#pragma once
// The chi-square distribution's tail, for the bounds `db compare` puts on an rms of z's: if n
// values are independent standard normals, n rms^2 is chi-square with n degrees of freedom.

namespace grainflow {

// P(X > x) for X chi-square with n degrees of freedom (the regularised upper incomplete gamma
// Q(n/2, x/2)), n >= 1
double chi_square_survival(double x, int n);

// the x with chi_square_survival(x, n) = alpha, alpha in (0, 1)
double chi_square_inverse_survival(double alpha, int n);

// the rms of n independent standard normals exceeds this with probability alpha:
// sqrt(chi_square_inverse_survival(alpha, n) / n)
double rms_z_bound(double alpha, int n);

}  // namespace grainflow
