// The velocity field's statistics against analytic cases: random Gaussian vortices of core a
// (stream function exp(-r^2 / 2a^2)) have C_yy(x) = (1 - x^2/2a^2) exp(-x^2/4a^2), zero at
// sqrt(2) a and lowest at sqrt(6) a, and C_xx along y the same, also across a Lees-Edwards
// boundary shifted by 0.37 Lx; a single mode of the cell lands in its shell of |k| and the
// spectrum sums to the field's energy (Parseval).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "grainflow/measure/velocity_field.hpp"

using namespace grainflow;

namespace {

struct Points {
  std::vector<double> x, y, ux, uy;
};

// n random points in an lx x ly cell; the field of `vortices` Gaussian vortices of core a and
// random sign, with their Lees-Edwards images (x + k shift + m lx, y + k ly)
Points vortex_field(std::mt19937_64& rng, std::size_t n, double lx, double ly, double shift, double a,
                    std::size_t vortices) {
  std::uniform_real_distribution<double> ux(0.0, lx), uy(0.0, ly), sign(-1.0, 1.0);
  std::vector<double> cx(vortices), cy(vortices), s(vortices);
  for (std::size_t v = 0; v < vortices; ++v) cx[v] = ux(rng), cy[v] = uy(rng), s[v] = sign(rng) > 0 ? 1.0 : -1.0;
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = ux(rng), y = uy(rng);
    double vx = 0.0, vy = 0.0;
    for (std::size_t v = 0; v < vortices; ++v)
      for (int k = -1; k <= 1; ++k)
        for (int m = -1; m <= 1; ++m) {
          const double dx = x - (cx[v] + k * shift + m * lx), dy = y - (cy[v] + k * ly);
          const double r2 = dx * dx + dy * dy;
          if (r2 > 36.0 * a * a) continue;
          // u = (d psi/dy, -d psi/dx) of psi = s exp(-r^2 / 2a^2)
          const double g = s[v] * std::exp(-r2 / (2.0 * a * a)) / (a * a);
          vx += -dy * g;
          vy += dx * g;
        }
    p.x.push_back(x), p.y.push_back(y), p.ux.push_back(vx), p.uy.push_back(vy);
  }
  return p;
}

// n random points carrying the sheared-frame mode (1, m) of the cell, cos(2 pi (s / lx + m y / ly))
// with s = x - shift y / ly (a field periodic on the Lees-Edwards cell), in u_x or in u_y
Points sheared_mode(std::uint64_t seed, int n, double lx, double ly, double shift, double m, bool in_ux) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, lx), uy(0.0, ly);
  Points p;
  for (int i = 0; i < n; ++i) {
    const double x = ux(rng), y = uy(rng), s = x - shift * y / ly;
    const double u = std::cos(2.0 * std::numbers::pi * (s / lx + m * y / ly));
    p.x.push_back(x), p.y.push_back(y), p.ux.push_back(in_ux ? u : 0.0), p.uy.push_back(in_ux ? 0.0 : u);
  }
  return p;
}

std::vector<double> normalised(const std::vector<double>& sum, const std::vector<double>& count) {
  std::vector<double> c(sum.size());
  for (std::size_t l = 0; l < sum.size(); ++l) c[l] = sum[l] / count[l];
  const double c0 = c[0];
  for (double& v : c) v /= c0;
  return c;
}

void expect_vortex_lengths(double shift) {
  const double lx = 100.0, ly = 100.0, a = 4.0;
  std::mt19937_64 rng(7);
  const std::size_t nx = field_cells(lx), ny = field_cells(ly);
  FieldCorrelations sum;
  for (int s = 0; s < 12; ++s) {
    const Points p = vortex_field(rng, 20000, lx, ly, shift, a, 150);
    const FieldCorrelations c =
        field_correlations({p.x.data(), p.y.data(), p.ux.data(), p.uy.data(), p.x.size(), lx, ly, shift}, nx, ny);
    if (s == 0)
      sum = c;
    else
      for (std::size_t l = 0; l < c.cyy_x.size(); ++l)
        sum.cyy_x[l] += c.cyy_x[l], sum.cyy_x_count[l] += c.cyy_x_count[l], sum.cxx_y[l] += c.cxx_y[l],
            sum.cxx_y_count[l] += c.cxx_y_count[l];
  }
  const double h = lx / static_cast<double>(nx);
  const std::vector<double> cyy = normalised(sum.cyy_x, sum.cyy_x_count), cxx = normalised(sum.cxx_y, sum.cxx_y_count);
  EXPECT_NEAR(first_zero(cyy, h), std::sqrt(2.0) * a, 0.08 * std::sqrt(2.0) * a) << "shift " << shift;
  EXPECT_NEAR(lowest_point(cyy, h), std::sqrt(6.0) * a, 0.08 * std::sqrt(6.0) * a) << "shift " << shift;
  // along y the lags cross the shifted boundary: the same lengths
  EXPECT_NEAR(first_zero(cxx, h), std::sqrt(2.0) * a, 0.08 * std::sqrt(2.0) * a) << "shift " << shift;
  EXPECT_NEAR(lowest_point(cxx, h), std::sqrt(6.0) * a, 0.08 * std::sqrt(6.0) * a) << "shift " << shift;
}

}  // namespace

TEST(VelocityField, GaussianVorticesGiveTheirAnalyticZeroAndMinimum) { expect_vortex_lengths(0.0); }

TEST(VelocityField, AcrossAShiftedBoundaryTheLengthsAreTheSame) { expect_vortex_lengths(37.0); }

TEST(VelocityField, LagsAcrossTheShiftedBoundaryMeetTheImageAsTheMinimumImageDoes) {
  // a field periodic on the Lees-Edwards cell, u_x = cos(2 pi (s / lx + y / ly)) with
  // s = x - shift y / ly: at fixed x its phase moves by 2 pi dy (1 - shift / lx) / ly, inside
  // the cell and across its boundary alike, so C_xx(dy) = cos of that at every lag; a crossing
  // pair that met an unshifted image would see another phase
  const double lx = 60.0, ly = 40.0, shift = 0.37 * lx;
  const Points p = sheared_mode(9, 30000, lx, ly, shift, 1.0, true);
  const std::size_t nx = field_cells(lx), ny = field_cells(ly);
  const FieldCorrelations c =
      field_correlations({p.x.data(), p.y.data(), p.ux.data(), p.uy.data(), p.x.size(), lx, ly, shift}, nx, ny);
  const std::vector<double> cxx = normalised(c.cxx_y, c.cxx_y_count);
  const double hy = ly / static_cast<double>(ny);
  for (std::size_t l = 1; l < cxx.size(); ++l) {
    const double dy = static_cast<double>(l) * hy;
    EXPECT_NEAR(cxx[l], std::cos(2.0 * std::numbers::pi * dy * (1.0 - shift / lx) / ly), 0.03) << "lag " << dy;
  }
}

// The correlations by their definition, written plainly: cloud-in-cell means on the cell and
// both of its image rows in full (every grain deposited three times), and every product of a
// cell of the cell's own rows with its partner at each lag, wrapped in x by %. The engine keeps
// only the image rows a lag reads, and runs each cell's lags as one contiguous loop.
FieldCorrelations correlations_by_definition(const Points& p, double lx, double ly, double shift, std::size_t nx,
                                             std::size_t ny) {
  const std::size_t rows = 2 * ny + 2;
  const double hx = lx / static_cast<double>(nx), hy = ly / static_cast<double>(ny);
  std::vector<double> w(nx * rows), ux(nx * rows), uy(nx * rows);
  const auto wrap = [](long i, long n) { return ((i % n) + n) % n; };
  for (std::size_t g = 0; g < p.x.size(); ++g)
    for (int k = -1; k <= 1; ++k) {
      const double gx = (p.x[g] + k * shift) / hx, gy = (p.y[g] + k * ly) / hy + 1.0;
      const double fx = std::floor(gx - 0.5), fy = std::floor(gy - 0.5);
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const long j = static_cast<long>(fy) + b;
          if (j < 0 || j >= static_cast<long>(rows)) continue;
          const auto c = static_cast<std::size_t>(j) * nx +
                         static_cast<std::size_t>(wrap(static_cast<long>(fx) + a, static_cast<long>(nx)));
          const double wt = (a ? gx - 0.5 - fx : 1.0 - (gx - 0.5 - fx)) * (b ? gy - 0.5 - fy : 1.0 - (gy - 0.5 - fy));
          w[c] += wt, ux[c] += wt * p.ux[g], uy[c] += wt * p.uy[g];
        }
    }
  for (std::size_t c = 0; c < w.size(); ++c)
    if (w[c] > 0.0) ux[c] /= w[c], uy[c] /= w[c];
  FieldCorrelations r;
  r.cyy_x.assign(nx / 2 + 1, 0.0), r.cyy_x_count.assign(nx / 2 + 1, 0.0);
  r.cxx_y.assign(ny / 2 + 1, 0.0), r.cxx_y_count.assign(ny / 2 + 1, 0.0);
  for (std::size_t j = 1; j <= ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t a = j * nx + i;
      if (w[a] <= 0.0) continue;
      for (std::size_t l = 0; l <= nx / 2; ++l) {
        const std::size_t b = j * nx + (i + l) % nx;
        if (w[b] > 0.0) r.cyy_x[l] += uy[a] * uy[b], r.cyy_x_count[l] += 1.0;
      }
      for (std::size_t l = 0; l <= ny / 2; ++l) {
        const std::size_t b = (j + l) * nx + i;
        if (w[b] > 0.0) r.cxx_y[l] += ux[a] * ux[b], r.cxx_y_count[l] += 1.0;
      }
    }
  return r;
}

TEST(VelocityField, TheCorrelationsAreTheirDefinitionsSums) {
  // Gaussian vortices across a shifted boundary, on grids odd and even each way; dense (every
  // cell holds grains) and sparse (many cells empty, so the counts differ by lag); on 1 and 3
  // threads, the same bits; and with one scratch reused between the correlations and the
  // spectrum, as the run's part does
  std::mt19937_64 rng(17);
  FieldScratch scratch;
  for (const auto& [lx, ly] : {std::pair{51.0, 37.0}, std::pair{37.0, 52.0}})
    for (const double shift : {0.0, 0.37 * lx, 0.93 * lx})
      for (const std::size_t n : {std::size_t{6000}, std::size_t{150}}) {
        const Points p = vortex_field(rng, n, lx, ly, shift, 3.0, 20);
        const std::size_t nx = field_cells(lx), ny = field_cells(ly);
        const FieldSample f{p.x.data(), p.y.data(), p.ux.data(), p.uy.data(), p.x.size(), lx, ly, shift};
        const FieldCorrelations want = correlations_by_definition(p, lx, ly, shift, nx, ny);
        const FieldCorrelations one = field_correlations(f, nx, ny, 1, scratch);
        energy_shells(f, nx, ny, nx + ny, scratch);  // leaves the scratch holding the other grid
        const FieldCorrelations three = field_correlations(f, nx, ny, 3, scratch);
        const auto expect_same = [&](const std::vector<double>& g, const std::vector<double>& e, const char* what) {
          ASSERT_EQ(g.size(), e.size()) << what;
          for (std::size_t l = 0; l < e.size(); ++l)
            EXPECT_NEAR(g[l], e[l], 1e-12 * std::abs(e[0])) << what << " lag " << l << " shift " << shift << " n " << n;
        };
        expect_same(one.cyy_x, want.cyy_x, "cyy_x");
        expect_same(one.cxx_y, want.cxx_y, "cxx_y");
        EXPECT_EQ(one.cyy_x_count, want.cyy_x_count) << "shift " << shift << " n " << n;
        EXPECT_EQ(one.cxx_y_count, want.cxx_y_count) << "shift " << shift << " n " << n;
        EXPECT_EQ(three.cyy_x, one.cyy_x) << "3 threads, shift " << shift << " n " << n;
        EXPECT_EQ(three.cxx_y, one.cxx_y) << "3 threads, shift " << shift << " n " << n;
        EXPECT_EQ(three.cxx_y_count, one.cxx_y_count);
        if (n == 150) {  // the sparse case has empty cells
          EXPECT_LT(want.cxx_y_count.back(), want.cxx_y_count.front());
        }
      }
}

TEST(VelocityField, AModeOfTheCellLandsInItsShellAndTheSpectrumSumsToItsEnergy) {
  const double lx = 80.0, ly = 60.0, shift = 0.37 * lx;
  // the sheared-frame mode (n, m) = (1, 2) in u_y
  const Points p = sheared_mode(3, 40000, lx, ly, shift, 2.0, false);
  const std::size_t nx = field_cells(lx), ny = field_cells(ly), shells = nx + ny;
  const std::vector<double> e =
      energy_shells({p.x.data(), p.y.data(), p.ux.data(), p.uy.data(), p.x.size(), lx, ly, shift}, nx, ny, shells);
  const double kx = 2.0 * std::numbers::pi / lx, ky = 2.0 * std::numbers::pi * 2.0 / ly - kx * shift / ly;
  const double dk = 2.0 * std::numbers::pi / std::max(lx, ly);
  const auto shell = static_cast<std::size_t>(std::hypot(kx, ky) / dk + 0.5);
  double total = 0.0;
  for (double v : e) total += v;
  EXPECT_GT(e[shell], 0.97 * total) << "shell " << shell;
  // Parseval: the cells' mean of U^2, 1/2 for a unit cosine less what the cloud-in-cell
  // smoothing of cells of 2 d takes from a wavelength of 25 d (a few per cent)
  EXPECT_NEAR(total, 0.5, 0.03);
}

// the spectrum's slope over the cell's longest wavelengths (the finite-size verdict's second
// reading, docs/model.md section 16): a power law's own exponent, whatever its prefactor
TEST(VelocityField, TheLongWaveSlopeOfAPowerLawIsItsExponent) {
  for (const double s : {-2.2, -1.0, 0.0, 0.4}) {
    std::vector<double> e = {5.0};  // shell 0, the mean flow's: not a wavelength of the cell
    for (int b = 1; b <= 10; ++b) e.push_back(3e-4 * std::pow(static_cast<double>(b), s));
    EXPECT_NEAR(long_wave_slope(e), s, 1e-12) << s;
    EXPECT_NEAR(long_wave_slope(e, 8), s, 1e-12) << s;
  }
  // only the first four shells count: a turn-over further in does not move it
  std::vector<double> turned = {0.0, 1.0, 0.5, 1.0 / 3.0, 0.25, 2.0, 2.0};
  EXPECT_NEAR(long_wave_slope(turned), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(long_wave_slope({0.0, 1.0, 0.0, 0.3, 0.2})));  // an empty shell
  EXPECT_TRUE(std::isnan(long_wave_slope({0.0, 1.0, 0.5})));            // too few shells
}
