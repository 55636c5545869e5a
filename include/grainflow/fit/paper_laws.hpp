#pragma once
// The paper's scaling laws fitted to a results database (one point per completed record):
//  1. delta a/(d gd^2) = c_a K^n_aK I^n_aI            (paper: n_aK = -1/4, n_aI = -5/4)
//  2. F = 1 + alpha K^-1/4 I^3/4 (alpha = 2.5), and the free form F - 1 = alpha' K^a I^b
//  3. delta v/(gd d) = c_v I^n_v (0.5, -1/2), and c K^m I^n for its K dependence (none)
//  4. Psi gd = c_Psi I^n_Psi (0.35, 1/2), and its K dependence
//  5. beta of the force tail rescaled by the modelled delta f (1.4)
//  6. F = 1 + s A (the paper's eq. 2: s = 1) and delta a = c delta v / sqrt(t_c Psi) (eq. 8)
// Weighted least squares in logarithms for power laws (weights from the records' standard
// errors), 95% intervals from the covariance and, as a check, a bootstrap over records.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace grainflow {

// Records whose cell the finite-size verdict calls too small (run/finite_size.hpp) are listed in
// "small_cells" and fitted, or left out with leave_out_small_cells (the `fit` command's default)
nlohmann::json fit_paper_laws(const nlohmann::json& database, int bootstrap_resamples = 1000, std::uint64_t seed = 1,
                              bool leave_out_small_cells = false);
// the human-readable table of a fit_paper_laws result
std::string fit_table(const nlohmann::json& fit);

}  // namespace grainflow
