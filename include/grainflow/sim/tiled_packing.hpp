#pragma once
// A large packing made from a small one (issue 32): a packing at rest at P, periodic in its own
// cell, repeated tiles x tiles times is at rest at P at once, since every seam is the tile's own
// periodic boundary. Its preparation then costs the tile's (17 t_i at 10^4 grains by FIRE) at
// every N, where any preparation that moves stress through the contacts needs at least one
// sound crossing of the whole cell (docs/performance.md "Large cells"). The copies would shear
// as one tile for ever, up to rounding: each grain is displaced by a small random `jitter`
// [d], independently in every copy, which the flow's chaos then amplifies
// (docs/model.md section 11, "Tiling"; measured there by tile_copy_correlation).
#include <cstdint>

#include "grainflow/sim/state_io.hpp"

namespace grainflow {

// the tile's displacement: small against the contacts' overlaps (P d K, 1e-3 d at K = 1e-3), so
// that the forces move by far less than FIRE's tolerance, large against rounding
inline constexpr double kTileJitter = 1e-7;

// The state `tile` (at rest, its cell unsheared) repeated tiles x tiles times: copy t = b tiles
// + a (column a, row b) holds grain id g of the tile as id t n + g, displaced by (a Lx, b Ly)
// and by the jitter drawn from `seed`'s stream; contact springs are copied onto the pairs of
// every copy, a pair across the tile's edge joining the neighbouring copy. Throws InputError
// ("--tiles") if tiles < 1 or the tile's cell is sheared.
SavedState tiled_state(const SavedState& tile, int tiles, double jitter, std::uint64_t seed);

// How much the copies still move as one: the correlation coefficient of the non-affine
// velocity v - gd (y - Ly/2) e_x of each grain with its copy one tile along x and one along y,
// sum u_i . u_i' / sqrt(sum |u_i|^2 sum |u_i'|^2) over both neighbours. 1 for copies that
// move alike, 0 +- 1/sqrt(N) for independent ones. Grains are found by id (t n + g).
double tile_copy_correlation(const Particles& grains, const LeesEdwardsBox& box, int tiles);

}  // namespace grainflow
