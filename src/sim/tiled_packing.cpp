#include "grainflow/sim/tiled_packing.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/random.hpp"

namespace grainflow {

namespace {
// slot of each id in `p` (ids 0 .. n-1)
std::vector<std::uint32_t> slots_by_id(const Particles& p) {
  std::vector<std::uint32_t> slot(p.size(), UINT32_MAX);
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.id[k] >= p.size() || slot[p.id[k]] != UINT32_MAX)
      throw InputError("--tiles", "the tile's grain ids are not 0..n-1");
    slot[p.id[k]] = static_cast<std::uint32_t>(k);
  }
  return slot;
}

// the copy `steps` tiles along x and y from copy t, periodic over the tiles x tiles copies
std::size_t neighbour_copy(std::size_t t, long sx, long sy, long tiles) {
  const long a = static_cast<long>(t) % tiles, b = static_cast<long>(t) / tiles;
  const long na = ((a + sx) % tiles + tiles) % tiles, nb = ((b + sy) % tiles + tiles) % tiles;
  return static_cast<std::size_t>(nb * tiles + na);
}
}  // namespace

SavedState tiled_state(const SavedState& tile, int tiles, double jitter, std::uint64_t seed) {
  if (tiles < 1) throw InputError("--tiles", "must be at least 1 (got " + std::to_string(tiles) + ")");
  if (tile.box.shift() != 0.0 || tile.box.shear_rate() != 0.0)
    throw InputError("--tiles", "the tile must be at rest in an unsheared cell");
  const Particles& g = tile.grains;
  const std::size_t n = g.size();
  const auto k = static_cast<std::size_t>(tiles);
  const double lx = tile.box.lx(), ly = tile.box.ly();
  SavedState out;
  out.box = LeesEdwardsBox(lx * static_cast<double>(tiles), ly * static_cast<double>(tiles), 0.0);
  out.time = tile.time;
  out.steps = tile.steps;
  out.strain = tile.strain;
  out.made_with = tile.made_with;
  Particles& p = out.grains;
  p.resize(n * k * k);
  // copies independent of the tile's own stream (which drew its gas)
  Random rng(seed ^ 0x7469'6c65'6a69'7474ULL);
  for (std::size_t t = 0; t < k * k; ++t) {
    const double ox = static_cast<double>(t % k) * lx, oy = static_cast<double>(t / k) * ly;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t s = t * n + i;
      double x = g.x[i] + ox + jitter * rng.uniform(-1.0, 1.0);
      double y = g.y[i] + oy + jitter * rng.uniform(-1.0, 1.0);
      double vx = g.vx[i];
      out.box.wrap(x, y, vx);
      x = out.box.wrap_x(x);
      p.x[s] = x;
      p.y[s] = y;
      p.vx[s] = vx;
      p.vy[s] = g.vy[i];
      p.omega[s] = g.omega[i];
      p.fx[s] = p.fy[s] = p.torque[s] = 0.0;
      p.radius[s] = g.radius[i];
      p.inv_mass[s] = g.inv_mass[i];
      p.inv_inertia[s] = g.inv_inertia[i];
      p.id[s] = static_cast<std::uint32_t>(t * n + g.id[i]);
    }
  }
  // each spring (i, j) joins copy t of i to the copy of j on the side its minimum image lies
  const std::vector<std::uint32_t> slot = slots_by_id(g);
  const std::size_t pairs = tile.pair_i.size();
  out.pair_i.reserve(pairs * k * k);
  out.pair_j.reserve(pairs * k * k);
  out.pair_xi.reserve(pairs * k * k);
  for (std::size_t c = 0; c < pairs; ++c) {
    if (tile.pair_i[c] >= n || tile.pair_j[c] >= n) throw InputError("--tiles", "a contact names an unknown grain");
    const std::uint32_t si = slot[tile.pair_i[c]], sj = slot[tile.pair_j[c]];
    const double dx = g.x[sj] - g.x[si], dy = g.y[sj] - g.y[si];
    // the image of j the pair uses in the unsheared tile: -1, 0 or +1 cells in each direction
    const auto sy = static_cast<long>(-std::nearbyint(dy / ly));
    const auto sx = static_cast<long>(-std::nearbyint(dx / lx));
    for (std::size_t t = 0; t < k * k; ++t) {
      out.pair_i.push_back(static_cast<std::uint32_t>(t * n + tile.pair_i[c]));
      out.pair_j.push_back(static_cast<std::uint32_t>(neighbour_copy(t, sx, sy, tiles) * n + tile.pair_j[c]));
      out.pair_xi.push_back(tile.pair_xi[c]);
      if (!tile.pair_roll.empty()) out.pair_roll.push_back(tile.pair_roll[c]);
    }
  }
  return out;
}

double tile_copy_correlation(const Particles& p, const LeesEdwardsBox& box, int tiles) {
  if (tiles < 2) return 0.0;
  const auto k = static_cast<std::size_t>(tiles);
  const std::size_t n = p.size() / (k * k);
  const std::vector<std::uint32_t> slot = slots_by_id(p);
  const double gd = box.shear_rate(), y_mid = 0.5 * box.ly();
  double cross = 0.0, self_a = 0.0, self_b = 0.0;
  for (std::size_t s = 0; s < p.size(); ++s) {
    const std::size_t t = p.id[s] / n, g = p.id[s] % n;
    const double ux = p.vx[s] - gd * (p.y[s] - y_mid), uy = p.vy[s];
    for (const std::size_t u : {neighbour_copy(t, 1, 0, tiles), neighbour_copy(t, 0, 1, tiles)}) {
      const std::uint32_t q = slot[u * n + g];
      const double qx = p.vx[q] - gd * (p.y[q] - y_mid), qy = p.vy[q];
      cross += ux * qx + uy * qy;
      self_a += ux * ux + uy * uy;
      self_b += qx * qx + qy * qy;
    }
  }
  return self_a > 0.0 && self_b > 0.0 ? cross / std::sqrt(self_a * self_b) : 0.0;
}

}  // namespace grainflow
