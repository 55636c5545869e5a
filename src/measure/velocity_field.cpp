#include "grainflow/measure/velocity_field.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <unsupported/Eigen/FFT>

#include "grainflow/core/parallel.hpp"

namespace grainflow {

namespace {

// the correlations' rows are summed in chunks of this many rows
constexpr std::size_t kRowChunk = 4;

long wrapped(long i, std::size_t n) {
  const long m = static_cast<long>(n);
  // a corner of a deposit is at most a cell or a shift of the images outside: no division then
  if (i < 0) i += m;
  if (i >= m) i -= m;
  if (i >= 0 && i < m) return i;
  return ((i % m) + m) % m;
}

// a cell's products with the cells at lags 0 .. lags-1 along a contiguous run (b[l], held[l]: the
// cell at lag l, 1 where it holds grains), added to sum[l] and count[l]; the loop is over
// independent lags, so it runs in vector lanes
void lag_products(double ua, const double* __restrict b, const double* __restrict held, std::size_t lags,
                  double* __restrict sum, double* __restrict count) {
  for (std::size_t l = 0; l < lags; ++l) sum[l] += ua * b[l], count[l] += held[l];
}

// Cell means of u on nx x rows cells (row-major), deposited by cloud-in-cell: periodic in x;
// in y periodic (`periodic_rows`) or, for the extended grid, deposits outside the rows dropped.
// Its arrays are the caller's scratch, cleared here.
struct Grid {
  std::size_t nx, rows;
  bool periodic_rows;
  std::vector<double>&w, &ux, &uy;
  Grid(std::size_t nx_, std::size_t rows_, bool periodic, FieldScratch& scratch)
      : nx(nx_), rows(rows_), periodic_rows(periodic), w(scratch.w), ux(scratch.ux), uy(scratch.uy) {
    w.assign(nx * rows, 0.0);
    ux.assign(nx * rows, 0.0);
    uy.assign(nx * rows, 0.0);
  }
  // (gx, gy): the position in cell units
  void add(double gx, double gy, double vx, double vy) {
    const double fx = std::floor(gx - 0.5), fy = std::floor(gy - 0.5);
    const double wx = gx - 0.5 - fx, wy = gy - 0.5 - fy;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        long j = static_cast<long>(fy) + b;
        if (periodic_rows) j = wrapped(j, rows);
        if (j < 0 || j >= static_cast<long>(rows)) continue;
        const std::size_t c =
            static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(wrapped(static_cast<long>(fx) + a, nx));
        const double wt = (a ? wx : 1.0 - wx) * (b ? wy : 1.0 - wy);
        w[c] += wt;
        ux[c] += wt * vx;
        uy[c] += wt * vy;
      }
  }
  void to_means() {
    for (std::size_t c = 0; c < w.size(); ++c)
      if (w[c] > 0.0) ux[c] /= w[c], uy[c] /= w[c];
  }
};

}  // namespace

FieldCorrelations field_correlations(const FieldSample& f, std::size_t nx, std::size_t ny, int threads) {
  FieldScratch scratch;
  return field_correlations(f, nx, ny, threads, scratch);
}

std::vector<double> energy_shells(const FieldSample& f, std::size_t nx, std::size_t ny, std::size_t shells) {
  FieldScratch scratch;
  return energy_shells(f, nx, ny, shells, scratch);
}

std::size_t field_cells(double l) { return std::max<std::size_t>(8, static_cast<std::size_t>(std::lround(l / 2.0))); }

FieldCorrelations field_correlations(const FieldSample& f, std::size_t nx, std::size_t ny, int threads,
                                     FieldScratch& scratch) {
  // the cell with its images above (x + shift, y + ly) and below (x - shift, y - ly), on stored
  // rows 0 .. ny + ny/2 (row 0 the image row below, the cell's own rows 1 .. ny): lags in y up to
  // ny/2 from the cell's rows then cross the shifted boundary as the minimum image of a pair
  // does, and the cells next to the boundary get every grain near them. An image whose deposit
  // starts past the last row a lag reads is left out, by the deposit's own first row.
  const double hx = f.lx / static_cast<double>(nx), hy = f.ly / static_cast<double>(ny);
  Grid g(nx, ny + ny / 2 + 1, false, scratch);
  const double past_last_row = static_cast<double>(g.rows);
  for (std::size_t i = 0; i < f.n; ++i)
    for (int k = -1; k <= 1; ++k) {
      const double yk = f.y[i] + k * f.ly;
      const double gy = yk / hy + 1.0;
      if (yk < -hy || std::floor(gy - 0.5) >= past_last_row) continue;
      g.add((f.x[i] + k * f.shift) / hx, gy, f.ux[i], f.uy[i]);
    }
  g.to_means();
  // each row twice over (periodic in x) and each column of the extended grid, with 1 where the
  // cell holds grains: a cell's products with every lag are then one contiguous multiply-add
  // (vector lanes), where an index wrapped by % for each product was most of the sample's time.
  // An empty cell's U is 0, so its products add nothing; the counts add its 0.
  const std::size_t rows = g.rows;
  std::vector<double>&uy_twice = scratch.uy_twice, &held_twice = scratch.held_twice;
  std::vector<double>&ux_cols = scratch.ux_cols, &held_cols = scratch.held_cols;
  uy_twice.resize(2 * nx * rows), held_twice.resize(2 * nx * rows);
  ux_cols.resize(nx * rows), held_cols.resize(nx * rows);
  for (std::size_t j = 0; j < rows; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t a = j * nx + i;
      const double held = g.w[a] > 0.0 ? 1.0 : 0.0;
      uy_twice[2 * j * nx + i] = uy_twice[2 * j * nx + nx + i] = g.uy[a];
      held_twice[2 * j * nx + i] = held_twice[2 * j * nx + nx + i] = held;
      ux_cols[i * rows + j] = g.ux[a];
      held_cols[i * rows + j] = held;
    }
  // the lag products of the cell's own rows 1 .. ny, in fixed chunks of rows added in order
  // (core/parallel.hpp): [cyy_x, its counts, cxx_y, its counts] at each lag
  const std::size_t lx_lags = nx / 2 + 1, ly_lags = ny / 2 + 1;
  const std::vector<double>& s = chunked_sums(
      ny, kRowChunk, 2 * (lx_lags + ly_lags), threads, scratch.sums, [&](std::size_t lo, std::size_t hi, double* out) {
        double *cyy = out, *cyy_n = out + lx_lags, *cxx = out + 2 * lx_lags, *cxx_n = cxx + ly_lags;
        for (std::size_t j = lo + 1; j <= hi; ++j)
          for (std::size_t i = 0; i < nx; ++i) {
            const std::size_t a = j * nx + i;
            if (g.w[a] <= 0.0) continue;
            const double uya = g.uy[a], uxa = g.ux[a];
            lag_products(uya, &uy_twice[2 * j * nx + i], &held_twice[2 * j * nx + i], lx_lags, cyy, cyy_n);
            lag_products(uxa, &ux_cols[i * rows + j], &held_cols[i * rows + j], ly_lags, cxx, cxx_n);
          }
      });
  FieldCorrelations c;
  c.cyy_x.assign(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(lx_lags));
  c.cyy_x_count.assign(s.begin() + static_cast<std::ptrdiff_t>(lx_lags),
                       s.begin() + static_cast<std::ptrdiff_t>(2 * lx_lags));
  c.cxx_y.assign(s.begin() + static_cast<std::ptrdiff_t>(2 * lx_lags),
                 s.begin() + static_cast<std::ptrdiff_t>(2 * lx_lags + ly_lags));
  c.cxx_y_count.assign(s.begin() + static_cast<std::ptrdiff_t>(2 * lx_lags + ly_lags), s.end());
  return c;
}

std::vector<double> energy_shells(const FieldSample& f, std::size_t nx, std::size_t ny, std::size_t shells,
                                  FieldScratch& scratch) {
  // the sheared frame: s = x - shift y / ly is periodic in s and y, with the cell's own modes
  const double hx = f.lx / static_cast<double>(nx), hy = f.ly / static_cast<double>(ny);
  Grid g(nx, ny, true, scratch);
  for (std::size_t i = 0; i < f.n; ++i) {
    double s = std::fmod(f.x[i] - f.shift * f.y[i] / f.ly, f.lx);
    if (s < 0.0) s += f.lx;
    g.add(s / hx, f.y[i] / hy, f.ux[i], f.uy[i]);
  }
  g.to_means();
  // each mode's shell, once for both components: sqrt, not std::hypot, whose overflow guard cost
  // more than the transforms (|k| is of order 1 / d)
  const double dk = 2.0 * std::numbers::pi / std::max(f.lx, f.ly);
  std::vector<std::size_t>& shell_of = scratch.shell_of;
  shell_of.resize(nx * ny);
  for (std::size_t i = 0; i < nx; ++i)
    for (std::size_t j = 0; j < ny; ++j) {
      // signed mode numbers, and the physical wave vector of the sheared-frame mode (n, m)
      const double n =
          static_cast<double>(i <= nx / 2 ? static_cast<long>(i) : static_cast<long>(i) - static_cast<long>(nx));
      const double m =
          static_cast<double>(j <= ny / 2 ? static_cast<long>(j) : static_cast<long>(j) - static_cast<long>(ny));
      const double kx = 2.0 * std::numbers::pi * n / f.lx;
      const double ky = 2.0 * std::numbers::pi * m / f.ly - kx * f.shift / f.ly;
      const auto shell = static_cast<std::size_t>(std::sqrt(kx * kx + ky * ky) / dk + 0.5);
      shell_of[i * ny + j] = std::min(shell, shells - 1);
    }
  Eigen::FFT<double> fft;
  std::vector<double> energy(shells, 0.0);
  const double norm = 1.0 / (static_cast<double>(nx * ny) * static_cast<double>(nx * ny));
  std::vector<std::complex<double>>&a = scratch.modes, &col = scratch.column, &out = scratch.transformed;
  a.resize(nx * ny), col.resize(ny), out.resize(std::max(nx, ny));
  for (const std::vector<double>* u : {&g.ux, &g.uy}) {
    // 2D transform: rows, then columns
    for (std::size_t j = 0; j < ny; ++j) fft.fwd(&a[j * nx], u->data() + j * nx, static_cast<Eigen::Index>(nx));
    for (std::size_t i = 0; i < nx; ++i) {
      for (std::size_t j = 0; j < ny; ++j) col[j] = a[j * nx + i];
      fft.fwd(out.data(), col.data(), static_cast<Eigen::Index>(ny));
      for (std::size_t j = 0; j < ny; ++j) energy[shell_of[i * ny + j]] += std::norm(out[j]) * norm;
    }
  }
  return energy;
}

double long_wave_slope(const std::vector<double>& energy, std::size_t shells) {
  if (shells < 2 || energy.size() <= shells) return NAN;
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t b = 1; b <= shells; ++b) {
    if (!(energy[b] > 0.0)) return NAN;
    const double x = std::log(static_cast<double>(b)), y = std::log(energy[b]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double n = static_cast<double>(shells);
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

double first_zero(const std::vector<double>& c, double h) {
  for (std::size_t j = 1; j < c.size(); ++j)
    if (c[j] <= 0.0 && c[j - 1] > 0.0) return h * (static_cast<double>(j - 1) + c[j - 1] / (c[j - 1] - c[j]));
  return NAN;
}

double lowest_point(const std::vector<double>& c, double h) {
  std::size_t low = 0;
  for (std::size_t j = 1; j < c.size(); ++j)
    if (c[j] < 0.0 && (low == 0 || c[j] < c[low])) low = j;
  if (low == 0) return NAN;
  if (low + 1 == c.size()) return h * static_cast<double>(low);  // at the last lag: no parabola
  // the parabola through the three lags, for a position between them
  const double den = c[low - 1] - 2.0 * c[low] + c[low + 1];
  const double off = den > 0.0 ? 0.5 * (c[low - 1] - c[low + 1]) / den : 0.0;
  return h * (static_cast<double>(low) + off);
}

}  // namespace grainflow
