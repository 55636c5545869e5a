#pragma once
// The spatial structure of a velocity field sampled at grain positions in a Lees-Edwards cell
// (lx, ly, shift: the image of a point (x, y) above the cell is (x + shift, y + ly)):
// - its two-point correlations C_yy along x and C_xx along y, over minimum images, from the
//   cell means of a grid (cloud-in-cell) that is extended by one image row across the shifted
//   boundary, so that a lag in y crosses it as a pair of grains does;
// - its energy spectrum on the cell's own wave vectors: the field is periodic in the sheared
//   coordinates (s, y), s = x - shift y / ly, so the modes exp(i 2 pi (n s / lx + m y / ly)) are
//   exactly the cell's, with physical wave vector k = (2 pi n / lx, 2 pi m / ly - 2 pi n shift / (lx ly)).
// The vortex size read from C_yy is our reading (docs/model.md section 16).
#include <complex>
#include <cstddef>
#include <vector>

#include "grainflow/core/parallel.hpp"

namespace grainflow {

struct FieldSample {
  const double* x;
  const double* y;
  const double* ux;
  const double* uy;
  std::size_t n;
  double lx, ly, shift;
};

// The grids and transforms of a sample, kept by a caller that samples often: at 10^4 grains,
// allocating and faulting in fresh pages for them was a third of a sample's time
struct FieldScratch {
  std::vector<double> w, ux, uy;             // the grid's weights and cell means
  std::vector<double> uy_twice, held_twice;  // each row twice over, for lags in x
  std::vector<double> ux_cols, held_cols;    // the grid by columns, for lags in y
  ChunkSums sums;                            // the correlations' row chunks
  std::vector<std::size_t> shell_of;         // each mode's shell of |k|
  std::vector<std::complex<double>> modes, column, transformed;
};

// grid cells of about 2 d: max(8, round(l / 2)) along a side of length l [d]
std::size_t field_cells(double l);

// sums over the grid of U_y(r) U_y(r + j hx e_x), j = 0 .. nx/2, and of U_x(r) U_x(r + j hy e_y),
// j = 0 .. ny/2 (U the cell mean of u; cells without grains left out), with the number of
// products in each; lags in cells
struct FieldCorrelations {
  std::vector<double> cyy_x, cyy_x_count, cxx_y, cxx_y_count;
};
FieldCorrelations field_correlations(const FieldSample& f, std::size_t nx, std::size_t ny, int threads = 1);

// E(k) in shells of width dk = 2 pi / max(lx, ly) of |k|: sum over the modes of a shell of
// (|U_x(k)|^2 + |U_y(k)|^2) / (nx ny)^2, of the sheared-frame grid's cell means; the sum over
// every shell is the mean of U_x^2 + U_y^2 over the cells (Parseval)
std::vector<double> energy_shells(const FieldSample& f, std::size_t nx, std::size_t ny, std::size_t shells);
// the same with the caller's scratch
FieldCorrelations field_correlations(const FieldSample& f, std::size_t nx, std::size_t ny, int threads,
                                     FieldScratch& scratch);
std::vector<double> energy_shells(const FieldSample& f, std::size_t nx, std::size_t ny, std::size_t shells,
                                  FieldScratch& scratch);

// where a correlation curve c[0..] (lag j at j * h) first falls to zero (linear between the
// lags), and where it is lowest below zero (the parabola through the lowest lag and its
// neighbours; the last lag itself if it is lowest there); NaN where there is none
double first_zero(const std::vector<double>& c, double h);
double lowest_point(const std::vector<double>& c, double h);

// The log-log slope of E(k) over the cell's longest wavelengths: least squares of ln E_b against
// ln b over shells b = 1 .. shells (shell b at |k| = b dk, so dk drops out). About 0 or above
// where the spectrum has turned over inside the cell (an energy-containing length shorter than
// the cell: its fluctuation energy has converged); -1 or below where E(k) still rises towards
// the cell's size, so that the energy, the integral of E over k >= 2 pi / L, grows at least as
// ln L. NaN unless shells 1 .. shells are all positive.
double long_wave_slope(const std::vector<double>& energy, std::size_t shells = 4);

}  // namespace grainflow
