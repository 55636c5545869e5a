#pragma once
// The cell's lowest standing shear wave (issue 33, docs/model.md section 16). At low I a sheared
// packing is an elastic solid on times short against 1/gammadot, and the periodic cell holds a
// shear wave of wavelength L_x (v_y varying along x; the one along y, L_y, is of the same
// length): psi(t) rings at its period L_x / c_t. The record's psi.ringing is the measured peak;
// this block sets it beside the period the affine shear modulus predicts.
#include <nlohmann/json.hpp>

namespace grainflow {

// c_t = sqrt(G / (rho phi)) with the affine shear modulus of an isotropic packing of Z contacts a
// grain, contact stiffnesses k_n and k_t and branch vectors of about one mean diameter,
//   G = (N_c / A) <r^2> (k_n + k_t) / 8,  N_c / A = Z phi / (2 pi <d^2> / 4),
// so c_t^2 = Z (k_n + k_t) / (4 pi rho) [d/t_i, d = 1] (<r^2> / <d^2> = 1 - w^2/6: 0.7% at w = 0.2,
// left out). For a triangular crystal (Z = 6, k_t = 0) it is the lattice's sqrt(3) k_n / 4 over
// its mass per area (test CellRinging.ACrystalsShearWaveRingsAtTheAffinePeriod).
double affine_shear_wave_speed(double contacts_per_grain, double kn, double kt, double rho);

// {"found", "significant", "period", "period_stderr", "weight", "weight_stderr",
//  "weight_all_peaks", "weight_all_peaks_stderr", "lifetime", "lifetime_stderr", "quality",
//  "window_short", "affine_shear_speed", "affine_shear_period", "period_over_affine", "from",
//  "method"} of a record with psi.ringing read by today's method (or only psi's curve, or a
// reading by an older method: then fitted again from the curve, without errors, "from": "psi
// curve"), observables.Z and derived kn, kt, rho; lx the cell's length. {"found": false} where
// psi has no ring.
nlohmann::json cell_ringing(const nlohmann::json& result, double lx);

// a record's block, or, for a record written before it (2026-12-24) or before the fit in time
// (2026-12-25), the same block computed from its psi curve and its velocity field's cell length
// (null lengths where those are not loaded)
nlohmann::json record_cell_ringing(const nlohmann::json& result);

}  // namespace grainflow
