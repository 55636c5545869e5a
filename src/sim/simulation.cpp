#include "grainflow/sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "grainflow/contact/contact_force.hpp"
#include "grainflow/core/counting_sort.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/core/parallel.hpp"
#include "grainflow/core/scalar_loop.hpp"

namespace grainflow {

namespace {

// sum over grains [lo, hi) of m u_a u_b (xx, xy, yy), u the velocity relative to the mean flow
std::array<double, 3> kinetic_sums(const Particles& p, double gd, double y_mid, std::size_t lo, std::size_t hi) {
  const double *vx = p.vx.data(), *vy = p.vy.data(), *y = p.y.data(), *im = p.inv_mass.data();
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  // summed in the vector lanes, an order fixed by the chunk [lo, hi), not by the thread count
  // (in list order, three chains of dependent adds made this 3% of the step)
#pragma omp simd reduction(+ : sxx, sxy, syy)
  for (std::size_t i = lo; i < hi; ++i) {
    const double m = 1.0 / im[i];
    const double ux = vx[i] - gd * (y[i] - y_mid);  // velocity relative to the mean flow
    const double uy = vy[i];
    sxx += m * ux * ux;
    sxy += m * ux * uy;
    syy += m * uy * uy;
  }
  return {sxx, sxy, syy};
}

Stress kinetic_from_sums(const std::array<double, 3>& k, double area) {
  const double inv_area = 1.0 / area;
  return {k[0] * inv_area, k[1] * inv_area, k[1] * inv_area, k[2] * inv_area};
}

}  // namespace

double stable_time_step(const Particles& p, const ContactLaw& law, double steps_per_collision) {
  // user input is held to [kMinStepsPerCollision, 1e5] by ShearRunSpec::validate; here any
  // positive n_c is taken, so that tests can drive the integrator past its stability limit
  if (!(steps_per_collision > 0.0 && steps_per_collision <= 1e5))
    throw InputError("nc", "steps per collision must be in (0, 1e5] (got " + std::to_string(steps_per_collision) + ")");
  // the two lightest grains make the fastest collision
  double m1 = INFINITY, m2 = INFINITY;
  for (double im : p.inv_mass) {
    const double m = 1.0 / im;
    if (m < m1) {
      m2 = m1;
      m1 = m;
    } else if (m < m2) {
      m2 = m;
    }
  }
  if (!std::isfinite(m2)) m2 = m1;
  const double m_eff = m1 * m2 / (m1 + m2);
  return law.contact_duration(m_eff) / steps_per_collision;
}

std::size_t force_block_grains(std::size_t n) {
  const auto chunks = static_cast<std::size_t>(std::ceil(8.0 * std::sqrt(static_cast<double>(n)) / kGrainChunk));
  return kGrainChunk * std::max<std::size_t>(1, chunks);
}

Simulation::Simulation(SimParams params, Particles grains, LeesEdwardsBox box)
    : params_(params), law_(make_contact_law(params.contact)), p_(std::move(grains)), box_(box) {
  if (p_.size() < 2) throw InputError("N", "must be >= 2 (got " + std::to_string(p_.size()) + ")");
  if (!(params_.skin > 0.0 && params_.skin <= 2.0))
    throw InputError("skin", "must be in (0, 2] [d] (got " + std::to_string(params_.skin) + ")");
  if (!(params_.pressure.response_time > 0.0))
    throw InputError("pressure-response", "must be > 0 (got " + std::to_string(params_.pressure.response_time) + ")");
  // a thread per min_grains_per_thread grains at most (results do not depend on the thread
  // count, docs/model.md §13)
  const auto most =
      static_cast<int>(std::max<std::size_t>(1, p_.size() / std::max<std::size_t>(1, params_.min_grains_per_thread)));
  params_.threads = std::clamp(params_.threads, 1, most);
  dt_ = stable_time_step(p_, law_, params_.steps_per_collision);
  double r_max = 0.0;
  for (double r : p_.radius) r_max = std::max(r_max, r);
  longest_contact_ = 2.0 * r_max;
  refresh();
}

void Simulation::refresh() {
  rebuild_list();
  compute_forces(0.0, false);  // the forces of the present state: the springs do not advance
  kinetic_ = kinetic_stress();
}

// Grains close in space are put close in memory (row-major order of list-sized cells), so the
// pair loop reads its neighbours from cache. The springs follow their grains.
void Simulation::sort_grains() {
  const std::size_t n = p_.size();
  const double reach = list_reach(p_, params_.skin);
  const int nx = std::max(1, static_cast<int>(box_.lx() / reach));
  const int ny = std::max(1, static_cast<int>(box_.ly() / reach));
  std::vector<std::uint32_t> key(n), new_of_old(n);
  const auto grains = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(params_.threads)
  for (long long i = 0; i < grains; ++i) {
    const int cx = std::min(nx - 1, static_cast<int>(p_.x[i] / box_.lx() * nx));
    const int cy = std::min(ny - 1, static_cast<int>(p_.y[i] / box_.ly() * ny));
    // serpentine rows keep the end of one row next to the start of the next
    key[i] = static_cast<std::uint32_t>(cy * nx + (cy % 2 == 0 ? cx : nx - 1 - cx));
  }
  // the grains by key, ties in slot order (a stable counting sort: core/counting_sort.hpp)
  CountingSort by_key;
  by_key.sort(key.data(), n, static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), params_.threads);
  const std::vector<std::uint32_t>& order = by_key.order;
#pragma omp parallel for schedule(static) num_threads(params_.threads)
  for (long long k = 0; k < grains; ++k) new_of_old[order[k]] = static_cast<std::uint32_t>(k);

  // springs keyed by the grains' new slots
  std::vector<std::uint32_t> a, b;
  std::vector<double> xi, roll;
  for (std::size_t k = 0; k < list_.pair_count(); ++k)
    if (history_.holds(k)) {
      a.push_back(new_of_old[list_.owner[k]]);
      b.push_back(new_of_old[list_.partner[k]]);
      xi.push_back(history_.xi[k]);
      if (!history_.roll.empty()) roll.push_back(history_.roll[k]);
    }
  p_.permute(order, params_.threads);
  KeyedHistory keyed = keyed_history(n, a, b, xi, roll, params_.threads);
  list_.row_start = std::move(keyed.rows);
  list_.partner = std::move(keyed.cols);
  history_ = std::move(keyed.history);
}

void Simulation::rebuild_list() {
  if (params_.sort_every_builds > 0 && list_builds_ % params_.sort_every_builds == 0) sort_grains();
  const std::vector<std::uint32_t> old_rows = list_.row_start, old_cols = list_.partner;
  list_.build(p_, box_, params_.skin, params_.threads);
  history_.carry_over(old_rows, old_cols, list_.row_start, list_.partner, params_.threads);
  update_pair_constants();
  moved_.reset(p_.size());
  ++list_builds_;
}

void Simulation::update_pair_constants() {
  const std::size_t n_pairs = list_.pair_count();
  pair_gamma_.resize(n_pairs);
  const auto pairs = static_cast<long long>(n_pairs);
#pragma omp parallel for schedule(static) num_threads(params_.threads)
  for (long long k = 0; k < pairs; ++k) {
    const double mi = p_.mass(list_.owner[k]), mj = p_.mass(list_.partner[k]);
    pair_gamma_[k] = law_.damping(mi * mj / (mi + mj));  // gamma_n = 2 zeta sqrt(m_eff k_n)
  }
  pair_fx_.assign(n_pairs, 0.0);
  pair_fy_.assign(n_pairs, 0.0);
  pair_ft_.assign(n_pairs, 0.0);
  if (law_.mu_roll > 0.0) {  // the rolling variant: its torque slots, and springs for a list made without
    pair_tr_.assign(n_pairs, 0.0);
    if (history_.roll.size() != n_pairs) history_.roll.assign(n_pairs, 0.0);
  }
  // the slots are zero; a spring carried over from the old list is the only state to clear
  pair_live_.resize(n_pairs);
#pragma omp parallel for schedule(static) num_threads(params_.threads)
  for (long long k = 0; k < pairs; ++k) pair_live_[k] = history_.holds(k) ? 1 : 0;
}

void Simulation::set_history(ContactHistory h) {
  history_ = std::move(h);
  if (law_.mu_roll > 0.0 && history_.roll.size() != history_.xi.size()) history_.roll.assign(history_.xi.size(), 0.0);
  std::fill(pair_live_.begin(), pair_live_.end(), std::uint8_t{1});  // any spring may be set
}

Simulation::SecondKickTimes Simulation::compute_forces(double spring_dt, bool second_kick) {
  const double dt = spring_dt;
  const ContactLaw law = law_;
  const LeesEdwardsBox box = box_;
  const std::uint32_t* owner = list_.owner.data();
  const std::uint32_t* partner = list_.partner.data();
  const double *x = p_.x.data(), *y = p_.y.data(), *vx = p_.vx.data(), *vy = p_.vy.data();
  const double *om = p_.omega.data(), *rad = p_.radius.data();
  const double* gamma = pair_gamma_.data();
  double* xi = history_.xi.data();
  double *pfx = pair_fx_.data(), *pfy = pair_fy_.data(), *pft = pair_ft_.data();
  std::uint8_t* live = pair_live_.data();
  double *fx = p_.fx.data(), *fy = p_.fy.data(), *tq = p_.torque.data();
  // every pair's force in its slot, for a reader after this step; the rolling pass reads them back
  const bool keep = keep_pair_forces_ || law_.mu_roll > 0.0;

  // Pair loop, in two passes over each chunk of the list (docs/performance.md):
  // 1. every listed pair: minimum image and contact test; an apart pair gets zero force and
  //    forgets its spring; touching pairs are compacted, in list order, with their branch vector;
  // 2. touching pairs only (a third of the list): the contact force, vectorised.
  // Neither pass branches on the contact or slip test (core/select.hpp, and blends in the
  // vector loop): those tests are random, and a mispredicted branch there flushed the pipeline
  // and serialised the long sqrt-divide chains of successive pairs; without branches they
  // overlap (1.8x faster at N = 10^4). The one branch left, clearing a pair that has just
  // parted, is rarely taken. Sums run in orders fixed by the chunks and blocks of the list: the
  // result does not depend on the thread count. [lo, hi) lies in the rows of one grain block,
  // whose grains end at grain_hi (force_block_grains() says why blocks).
  auto pair_range = [=](std::size_t lo, std::size_t hi, std::uint32_t grain_hi) {
    const LeesEdwardsBox b = box;  // local copies stay in registers across the stores
    const ContactLaw l = law;
    const double h = dt;
    alignas(64) std::uint32_t touch[kPairChunk];
    alignas(64) double tdx[kPairChunk], tdy[kPairChunk], td2[kPairChunk];
    alignas(64) double timage[kPairChunk];
    std::size_t nt = 0;
    for (std::size_t k = lo; k < hi; ++k) {
      const std::uint32_t i = owner[k], j = partner[k];
      const ImageDisplacement r = b.minimum_image(x[j] - x[i], y[j] - y[i]);
      const double dist2 = r.dx * r.dx + r.dy * r.dy;
      const double reach = rad[i] + rad[j];
      const bool touching = dist2 < reach * reach;
      // apart: zero force and the spring forgotten. Only a pair that touched at the last
      // evaluation has anything to clear; that is rare, so this branch is predicted, where
      // clearing every apart pair cost four stores a pair.
      const unsigned stale = live[k] & (static_cast<unsigned>(touching) ^ 1u);  // no short-circuit
      if (__builtin_expect(stale != 0, 0)) {
        pfx[k] = pfy[k] = pft[k] = 0.0;
        xi[k] = 0.0;
        live[k] = 0;
      }
      touch[nt] = static_cast<std::uint32_t>(k);
      tdx[nt] = r.dx;
      tdy[nt] = r.dy;
      td2[nt] = dist2;
      timage[nt] = r.k;
      nt += touching ? 1 : 0;
    }
    // Pass 2, per block of touching pairs, in three loops: (a) gather each pair's inputs into
    // contiguous buffers; (b) the force, a loop without branches over those buffers that the
    // compiler vectorises (8 pairs an AVX-512 instruction; 1.15x on the whole step); (c) the
    // springs back in list order, and each force added to both grains (Newton's third law) in
    // list order, or to the partner through the pair's slot when it is in a later block.
    std::array<double, 8> acc{};
    auto force_blocks = [&](auto frictional, auto clipped, auto damped) {
      for (std::size_t c0 = 0; c0 < nt; c0 += kForceBlock) {
        const std::size_t m = std::min(kForceBlock, nt - c0);
        alignas(64) double gdvx[kForceBlock], gdvy[kForceBlock], gri[kForceBlock], grj[kForceBlock];
        alignas(64) double gomi[kForceBlock], gomj[kForceBlock], ggam[kForceBlock], gxi[kForceBlock];
        for (std::size_t c = 0; c < m; ++c) {
          std::uint32_t k = touch[c0 + c];
          keep_scalar(k);  // scalar loads beat the AVX-512 gathers GCC would make of this loop
          const std::uint32_t i = owner[k], j = partner[k];
          // relative velocity of i with respect to j's image, including the Lees-Edwards jump
          gdvx[c] = vx[i] - b.image_vx(vx[j], timage[c0 + c]);
          gdvy[c] = vy[i] - vy[j];
          gri[c] = rad[i];
          grj[c] = rad[j];
          gomi[c] = om[i];
          gomj[c] = om[j];
          ggam[c] = gamma[k];
          gxi[c] = xi[k];
        }
        alignas(64) double ofx[kForceBlock], ofy[kForceBlock], oft[kForceBlock];
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0, s5 = 0.0, s6 = 0.0, s7 = 0.0;
#pragma omp simd reduction(+ : s0, s1, s2, s3, s4, s5, s6, s7)
        for (std::size_t c = 0; c < m; ++c) {
          const double rdx = tdx[c0 + c], rdy = tdy[c0 + c];
          const double dist = std::sqrt(td2[c0 + c]);
          const PairKinematics kin =
              pair_kinematics(rdx, rdy, dist, gri[c], grj[c], gdvx[c], gdvy[c], gomi[c], gomj[c]);
          double spring = gxi[c];
          const ContactForce f = frictional
                                     ? frictional_contact_force<decltype(clipped)::value, decltype(damped)::value>(
                                           l, ggam[c], kin, h, spring)
                                     : frictionless_contact_force<decltype(clipped)::value>(l, ggam[c], kin, spring);
          gxi[c] = spring;
          // force on i: -f_n n + f_t t, with t = (-n_y, n_x)
          ofx[c] = -f.fn * kin.nx - f.ft * kin.ny;
          ofy[c] = -f.fn * kin.ny + f.ft * kin.nx;
          oft[c] = f.ft;
          // a contact counts once it bears force (an overlap whose clipped force is zero is
          // parting); affine stiffness k_n r_a^4 / r^2 of a loaded contact. A ternary, not
          // select(): GCC turned select(f_n > 0) into a branch, which stops vectorisation.
          const double bearing = f.fn > 0.0 ? 1.0 : 0.0;
          const double kn_r2 = bearing * l.kn * (kin.inv_dist * kin.inv_dist);  // one division a pair
          // virial with the force on j (-F_i) and the branch vector r_j - r_i; summed in the
          // vector lanes, in an order fixed by the block, not by the thread count
          s0 -= ofx[c] * rdx;
          s1 -= ofx[c] * rdy;
          s2 -= ofy[c] * rdx;
          s3 -= ofy[c] * rdy;
          s4 += kn_r2 * (rdx * rdx) * (rdx * rdx);
          s5 += kn_r2 * (rdy * rdy) * (rdy * rdy);
          s6 += bearing;
          s7 += f.sliding ? bearing : 0.0;
        }
        acc[0] += s0;
        acc[1] += s1;
        acc[2] += s2;
        acc[3] += s3;
        acc[4] += s4;
        acc[5] += s5;
        acc[6] += s6;
        acc[7] += s7;
        for (std::size_t c = 0; c < m; ++c) {
          const std::uint32_t k = touch[c0 + c];
          const std::uint32_t i = owner[k], j = partner[k];
          xi[k] = gxi[c];
          live[k] = 1;
          fx[i] += ofx[c];
          fy[i] += ofy[c];
          tq[i] += oft[c];  // f_t sums; times r_i once the grain's sum is whole
          const bool later_block = j >= grain_hi;
          if (!later_block) {
            fx[j] -= ofx[c];
            fy[j] -= ofy[c];
            tq[j] += oft[c];  // both grains turn the same way: T_i = r_i f_t, T_j = r_j f_t
          }
          if (keep || later_block) {
            pfx[k] = ofx[c];
            pfy[k] = ofy[c];
            pft[k] = oft[c];
          }
        }
      }
    };
    // the forms picked outside the loops: frictionless (no tangential spring, torque or slip
    // test) or not; the clipped dashpot (the model) or the unclipped variant; no tangential
    // dashpot (the model) or one (a variant). Each flag a compile-time constant in the loop.
    auto with_flag = [](bool on, auto&& next) {
      if (on)
        next(std::true_type{});
      else
        next(std::false_type{});
    };
    with_flag(l.mu != 0.0, [&](auto frictional) {
      with_flag(l.clipped, [&](auto clipped) {
        with_flag(l.mu != 0.0 && l.tangential_damping > 0.0,
                  [&](auto damped) { force_blocks(frictional, clipped, damped); });
      });
    });
    return acc;
  };
  // The rolling variant (contact/contact_force.hpp rolling_force), a pass of its own over the
  // chunk the force pass has just done, so that the model's loops stay exactly as they are:
  // every pair without force forgets its rolling spring; a loaded pair advances it, with f_n
  // read back from its force, -F_i . n.
  double* roll = law_.mu_roll > 0.0 ? history_.roll.data() : nullptr;
  double* ptr = law_.mu_roll > 0.0 ? pair_tr_.data() : nullptr;
  auto rolling_range = [=](std::size_t lo, std::size_t hi) {
    const LeesEdwardsBox b = box;
    const ContactLaw l = law;
    for (std::size_t k = lo; k < hi; ++k) {
      if (pfx[k] == 0.0 && pfy[k] == 0.0) {
        roll[k] = ptr[k] = 0.0;
        continue;
      }
      const std::uint32_t i = owner[k], j = partner[k];
      const ImageDisplacement r = b.minimum_image(x[j] - x[i], y[j] - y[i]);
      const double dist = std::sqrt(r.dx * r.dx + r.dy * r.dy);
      const double fn = std::abs(pfx[k] * r.dx + pfy[k] * r.dy) / dist;  // |f_n|: the cap of an unclipped one too
      const double r_eff = rad[i] * rad[j] / (rad[i] + rad[j]);          // R* = r_i r_j / (r_i + r_j)
      ptr[k] = r_eff * rolling_force(l.kr, l.mu_roll, fn, r_eff * (om[i] - om[j]), dt, roll[k]);
    }
  };
  // After the barrier, each grain's sum made whole: the pairs of earlier blocks where it is the
  // partner, from their slots in pair order. Those are the first of its column (a column is in
  // pair order, and an earlier block's pairs precede the grain's own block's first pair).
  // [lo, hi) lies in one block (a block is whole grain chunks).
  const std::uint32_t *row = list_.row_start.data(), *col = list_.col_start.data(), *cp = list_.col_pair.data();
  const std::size_t n = p_.size();
  const std::size_t block_grains = force_block_grains(n);
  auto finish_range = [=](std::size_t lo, std::size_t hi) {
    const std::uint32_t block_first_pair = row[lo / block_grains * block_grains];
    for (std::size_t i = lo; i < hi; ++i) {
      double gx = fx[i], gy = fy[i], gt = tq[i];
      for (std::uint32_t m = col[i]; m < col[i + 1] && cp[m] < block_first_pair; ++m) {
        const std::uint32_t k = cp[m];
        gx -= pfx[k];
        gy -= pfy[k];
        gt += pft[k];
      }
      fx[i] = gx;
      fy[i] = gy;
      tq[i] = rad[i] * gt;
      if (ptr) {  // the rolling variant: R* f_r on the owner, -R* f_r on the partner
        double gr = 0.0;
        for (std::uint32_t k = row[i]; k < row[i + 1]; ++k) gr += ptr[k];
        for (std::uint32_t m = col[i]; m < col[i + 1]; ++m) gr -= ptr[cp[m]];
        tq[i] += gr;
      }
    }
  };

  // One parallel region for the whole pass (a region costs about 4 us on two threads here):
  // the grain blocks' pairs, one barrier, then per chunk of grains the sums made whole and, in
  // a step, the second half kick and the kinetic stress of the same grains while they are in
  // cache. The kinetic sums use the chunks of kinetic_stress(): the same bits as a separate pass.
  const std::size_t blocks = chunk_count(n, block_grains);
  const long long grain_chunks = static_cast<long long>(chunk_count(n, kGrainChunk));
  partials8_.assign(blocks, {});
  partials3_.assign(second_kick ? static_cast<std::size_t>(grain_chunks) : 0, {});
  const double half_dt = 0.5 * dt_, gd = box_.shear_rate(), y_mid = 0.5 * box_.ly();
  SecondKickTimes times;
  using clock = std::chrono::steady_clock;
  block_claims_.reset(blocks, params_.threads);
#pragma omp parallel num_threads(params_.threads)
  {
    block_claims_.run([&](std::size_t c) {
      const Block g = chunk_block(c, n, block_grains);
      std::fill(fx + g.lo, fx + g.hi, 0.0);  // only this block's pairs add to them directly
      std::fill(fy + g.lo, fy + g.hi, 0.0);
      std::fill(tq + g.lo, tq + g.hi, 0.0);
      std::array<double, 8> acc{};
      for (std::size_t lo = row[g.lo]; lo < row[g.hi]; lo += kPairChunk) {
        const std::size_t hi = std::min<std::size_t>(row[g.hi], lo + kPairChunk);
        const std::array<double, 8> s = pair_range(lo, hi, static_cast<std::uint32_t>(g.hi));
        for (std::size_t m = 0; m < 8; ++m) acc[m] += s[m];
        if (roll) rolling_range(lo, hi);
      }
      partials8_[c] = acc;
    });
#pragma omp barrier
    // every block's pairs are added, and the pairs into later blocks are in their slots
    const bool timed = omp_get_thread_num() == 0;  // the phase split is the first thread's
#pragma omp for schedule(static)
    for (long long c = 0; c < grain_chunks; ++c) {
      const Block b = chunk_block(static_cast<std::size_t>(c), n, kGrainChunk);
      finish_range(b.lo, b.hi);
      if (!second_kick) continue;
      const auto t0 = timed ? clock::now() : clock::time_point{};
      kick_range(p_, half_dt, b.lo, b.hi);
      const auto t1 = timed ? clock::now() : clock::time_point{};
      partials3_[static_cast<std::size_t>(c)] = kinetic_sums(p_, gd, y_mid, b.lo, b.hi);
      if (timed) {
        const auto t2 = clock::now();
        times.kick += std::chrono::duration<double>(t1 - t0).count();
        times.kinetic += std::chrono::duration<double>(t2 - t1).count();
      }
    }
  }

  const std::array<double, 8> sums = sum_in_order(partials8_);
  const double inv_area = 1.0 / box_.area();
  summary_.contact = {sums[0] * inv_area, sums[1] * inv_area, sums[2] * inv_area, sums[3] * inv_area};
  summary_.stiffness_xx = sums[4] * inv_area;
  summary_.stiffness_yy = sums[5] * inv_area;
  summary_.contacts = sums[6];
  summary_.sliding = sums[7];
  pair_forces_kept_ = keep;
  if (!std::isfinite(sums[0] + sums[3]))
    throw SimulationError("non-finite contact force at step " + std::to_string(steps_) + " (time step too large?)");
  if (second_kick) {
    kinetic_ = kinetic_from_sums(sum_in_order(partials3_), box_.area());
    if (!std::isfinite(kinetic_.xx + kinetic_.yy))
      throw SimulationError("non-finite velocity at step " + std::to_string(steps_));
  }
  return times;
}

const std::vector<double>& Simulation::pair_fx() const {
  if (!pair_forces_kept_)
    throw std::logic_error("the pair forces of step " + std::to_string(steps_) +
                           " were not kept: call keep_pair_forces(true) before the step whose forces are read");
  return pair_fx_;
}

const std::vector<double>& Simulation::pair_fy() const {
  (void)pair_fx();  // the same check
  return pair_fy_;
}

Stress Simulation::kinetic_stress() const {
  const double gd = box_.shear_rate(), y_mid = 0.5 * box_.ly();
  const std::array<double, 3> k =
      chunked_sum<3>(p_.size(), kGrainChunk, params_.threads, partials3_,
                     [&](std::size_t lo, std::size_t hi) { return kinetic_sums(p_, gd, y_mid, lo, hi); });
  return kinetic_from_sums(k, box_.area());
}

Stress Simulation::stress() const {
  const Stress& c = summary_.contact;
  return {c.xx + kinetic_.xx, c.xy + kinetic_.xy, c.yx + kinetic_.yx, c.yy + kinetic_.yy};
}

double Simulation::solid_fraction() const {
  double a = 0.0;
  for (double r : p_.radius) a += std::numbers::pi * r * r;
  return a / box_.area();
}

double Simulation::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    e += 0.5 * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]) / p_.inv_mass[i] +
         0.5 * p_.omega[i] * p_.omega[i] / p_.inv_inertia[i];
  return e;
}

CellRescale Simulation::cell_rescale() {
  const Stress s = stress();
  // the area term: sigma ~ W / A also falls as the cell grows at fixed contact forces
  switch (params_.control) {
    case CellControl::Fixed:
      return {};
    case CellControl::NormalStressY:
      return {1.0, std::exp(params_.pressure.log_increment(s.yy, summary_.stiffness_yy + s.yy, dt_))};
    case CellControl::IsotropicXY:
      return {std::exp(params_.pressure.log_increment(s.xx, summary_.stiffness_xx + s.xx, dt_)),
              std::exp(params_.pressure.log_increment(s.yy, summary_.stiffness_yy + s.yy, dt_))};
  }
  return {};
}

void Simulation::step() {
  using clock = std::chrono::steady_clock;
  auto lap = [last = clock::now()](double& into) mutable {
    const auto now = clock::now();
    into += std::chrono::duration<double>(now - last).count();
    last = now;
  };
  PhaseTimes& pt = phase_times_;

  // 1. the cell: lengths from the pressure control (stress at t), shift from the shear
  const LeesEdwardsBox old_box = box_;
  CellRescale scale = cell_rescale();
  scale.mean_flow = params_.mean_flow_follows_height;
  box_.advance_shift(dt_);
  box_.set_lengths(box_.lx() * scale.sx, box_.ly() * scale.sy);
  lap(pt.pressure);

  // 2. first half kick with the forces at t; drift, affine rescale and Lees-Edwards wrap;
  //    displacement since the list was built
  const double d_max = kick_and_drift(p_, 0.5 * dt_, old_box, box_, scale, dt_, moved_, params_.threads);
  moved_.strain += old_box.shear_rate() * dt_;
  moved_.log_dilation += std::abs(std::log(scale.sx)) + std::abs(std::log(scale.sy));
  lap(pt.integrate);

  // 3. a new list only once the skin may be spent
  if (list_is_stale(d_max, moved_.strain, moved_.log_dilation, longest_contact_, params_.skin)) rebuild_list();
  lap(pt.neighbor);

  // 4. forces at t + dt (with the contact stress and stiffness), springs advanced by v_t dt;
  //    then the second half kick and the kinetic stress read by the next pressure update
  const SecondKickTimes kick_times = compute_forces(dt_, true);
  lap(pt.forces);
  pt.forces -= kick_times.kick + kick_times.kinetic;
  pt.integrate += kick_times.kick;
  pt.pressure += kick_times.kinetic;

  time_ += dt_;
  strain_ += old_box.shear_rate() * dt_;
  ++steps_;
}

nlohmann::json Simulation::exact_state() const {
  const Particles& p = p_;
  nlohmann::json j;
  j["particles"] = {{"x", p.x},
                    {"y", p.y},
                    {"vx", p.vx},
                    {"vy", p.vy},
                    {"omega", p.omega},
                    {"fx", p.fx},
                    {"fy", p.fy},
                    {"torque", p.torque},
                    {"radius", p.radius},
                    {"inv_mass", p.inv_mass},
                    {"inv_inertia", p.inv_inertia},
                    {"id", p.id}};
  j["box"] = {box_.lx(), box_.ly(), box_.shift(), box_.shear_rate()};
  j["list"] = {{"row_start", list_.row_start},
               {"partner", list_.partner},
               {"owner", list_.owner},
               {"col_start", list_.col_start},
               {"col_pair", list_.col_pair}};
  j["xi"] = history_.xi;
  if (!history_.roll.empty()) j["roll"] = history_.roll;
  j["moved"] = {{"dx", moved_.dx}, {"dy", moved_.dy}, {"strain", moved_.strain}, {"log_dilation", moved_.log_dilation}};
  const ForceSummary& f = summary_;
  j["summary"] = {f.contact.xx,   f.contact.xy,   f.contact.yx, f.contact.yy,
                  f.stiffness_xx, f.stiffness_yy, f.contacts,   f.sliding};
  j["kinetic"] = {kinetic_.xx, kinetic_.xy, kinetic_.yx, kinetic_.yy};
  j["clock"] = {{"time", time_}, {"strain", strain_}, {"steps", steps_}, {"list_builds", list_builds_}};
  j["control"] = {{"mode", static_cast<int>(params_.control)}, {"response_time", params_.pressure.response_time}};
  return j;
}

namespace {

Particles particles_of_exact_state(const nlohmann::json& j) {
  const auto& q = j.at("particles");
  auto col = [&](const char* k) { return q.at(k).get<std::vector<double>>(); };
  Particles p;
  p.x = col("x"), p.y = col("y"), p.vx = col("vx"), p.vy = col("vy"), p.omega = col("omega");
  p.fx = col("fx"), p.fy = col("fy"), p.torque = col("torque"), p.radius = col("radius");
  p.inv_mass = col("inv_mass"), p.inv_inertia = col("inv_inertia");
  p.id = q.at("id").get<std::vector<std::uint32_t>>();
  for (const auto* c : {&p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque, &p.radius, &p.inv_mass, &p.inv_inertia})
    if (c->size() != p.size()) throw InputError("checkpoint", "its grain columns differ in length");
  if (p.id.size() != p.size()) throw InputError("checkpoint", "its grain columns differ in length");
  return p;
}

LeesEdwardsBox box_of_exact_state(const nlohmann::json& j) {
  const auto& b = j.at("box");
  LeesEdwardsBox box(b[0].get<double>(), b[1].get<double>(), b[3].get<double>());
  box.set_shift(b[2].get<double>());
  return box;
}

}  // namespace

std::unique_ptr<Simulation> restore_simulation(SimParams params, const nlohmann::json& exact) {
  auto sim = std::make_unique<Simulation>(params, particles_of_exact_state(exact), box_of_exact_state(exact));
  sim->restore_exact_state(exact);
  return sim;
}

void Simulation::restore_exact_state(const nlohmann::json& j) {
  if (j.at("particles").at("x").size() != p_.size())
    throw InputError("checkpoint", "holds a different number of grains");
  p_ = particles_of_exact_state(j);
  box_ = box_of_exact_state(j);
  const auto& l = j.at("list");
  list_.row_start = l.at("row_start").get<std::vector<std::uint32_t>>();
  list_.partner = l.at("partner").get<std::vector<std::uint32_t>>();
  list_.owner = l.at("owner").get<std::vector<std::uint32_t>>();
  list_.col_start = l.at("col_start").get<std::vector<std::uint32_t>>();
  list_.col_pair = l.at("col_pair").get<std::vector<std::uint32_t>>();
  history_.xi = j.at("xi").get<std::vector<double>>();
  history_.roll = j.value("roll", std::vector<double>{});
  const auto& m = j.at("moved");
  moved_.dx = m.at("dx").get<std::vector<double>>();
  moved_.dy = m.at("dy").get<std::vector<double>>();
  moved_.strain = m.at("strain").get<double>();
  moved_.log_dilation = m.at("log_dilation").get<double>();
  const auto& s = j.at("summary");
  summary_.contact = {s[0].get<double>(), s[1].get<double>(), s[2].get<double>(), s[3].get<double>()};
  summary_.stiffness_xx = s[4].get<double>();
  summary_.stiffness_yy = s[5].get<double>();
  summary_.contacts = s[6].get<double>();
  summary_.sliding = s[7].get<double>();
  const auto& k = j.at("kinetic");
  kinetic_ = {k[0].get<double>(), k[1].get<double>(), k[2].get<double>(), k[3].get<double>()};
  const auto& c = j.at("clock");
  time_ = c.at("time").get<double>();
  strain_ = c.at("strain").get<double>();
  steps_ = c.at("steps").get<std::int64_t>();
  list_builds_ = c.at("list_builds").get<std::int64_t>();
  params_.control = static_cast<CellControl>(j.at("control").at("mode").get<int>());
  params_.pressure.response_time = j.at("control").at("response_time").get<double>();
  update_pair_constants();    // per-pair constants and slots follow the restored list
  pair_forces_kept_ = false;  // its slots are zero, not the saved step's forces
}

}  // namespace grainflow
