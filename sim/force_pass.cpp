#include "force_pass.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "divergence.hpp"
#include "error.hpp"

namespace gs::sim {

namespace {

constexpr std::size_t grain_block = NeighbourList::grain_block;

/// Loads one byte of a line and discards it. A real load, not a prefetch hint: a burst of
/// prefetches for lines another core holds was dropped (no gain), loads are not. Asked for all
/// at once at the start of a phase, the lines another core wrote (the views of the grains across
/// a share boundary, the forces left in cross slots) arrive with their transfers overlapping,
/// instead of one miss at a time (docs/performance.md, "Two threads on this machine").
inline void touch(const void* line) {
  const unsigned char byte = *static_cast<const volatile unsigned char*>(line);
  asm volatile("" : : "r"(byte));
}

/// The views of the grains beyond block `end` that blocks [begin, end) pair with.
void fetch_far_views(const NeighbourList& list, const GrainView* view, std::size_t begin, std::size_t end) {
  const std::uint32_t limit = static_cast<std::uint32_t>(end * grain_block);
  for (std::size_t b = begin; b < end; ++b)
    for (std::uint32_t e = list.far_offset[b + 1]; e > list.far_offset[b] && list.block_far[e - 1] >= limit; --e)
      touch(&view[list.block_far[e - 1]]);
}

struct Active { std::uint32_t p; int row; double dx, dy; };  // no initialisers
struct Metric { double dist2, reach; };                       // apart, for the vectorised roots
struct Roots { double dist, inverse, root_h; };

/// Per-thread work arrays of the pair loop.
struct Scratch {
  std::vector<std::uint32_t> check;
  std::vector<Active> active;
  std::vector<Metric> metric;
  std::vector<Roots> roots;
};

/// Passes 0 and 1 of a block's pairs [begin, end): the pairs due for a distance check
/// (NeighbourList::after_drift), compacted without branches; then, also without branches,
/// those that touch now or touched at the last step (those are always due). About half do, at
/// random, so a branch would mispredict often. A pair found apart is due again once the clock
/// has advanced by a lower bound of its gap: g = |r| − ρ ≥ (min(|r|², R²) − ρ²) / 2R for
/// ρ ≤ R (no square root). Returns how many are active.
inline std::size_t select_active(NeighbourList& list, const GrainView* view, const Box& box,
                                 std::size_t begin, std::size_t end, Scratch& s) {
  double* due = list.due.data();
  const Pair* pair = list.pairs.data();
  const double clock = list.clock();
  const double reach_bound2 = list.reach() * list.reach(), inverse_two_reach = 0.5 / list.reach();
  if (s.check.size() < end - begin) s.check.resize(end - begin);
  std::size_t checks = 0;
  for (std::size_t p = begin; p < end; ++p) {
    s.check[checks] = static_cast<std::uint32_t>(p);
    checks += due[p] <= clock;
  }
  if (s.active.size() < checks) {
    s.active.resize(checks);
    s.metric.resize(checks);
    s.roots.resize(checks);
  }
  std::size_t count = 0;
  for (std::size_t e = 0; e < checks; ++e) {
    const std::uint32_t p = s.check[e];
    const Pair& q = pair[p];
    const GrainView& a = view[q.i];
    const GrainView& b = view[q.j];
    int row;
    const Vec2 dr = box.minimum_image_in_cell(b.position - a.position, row);
    const double reach = a.radius + b.radius;
    const double dist2 = norm2(dr);
    s.active[count] = {p, row, dr.x, dr.y};
    s.metric[count] = {dist2, reach};
    count += (dist2 < reach * reach) | (q.h > 0);
    due[p] = clock + (std::min(dist2, reach_bound2) - reach * reach) * inverse_two_reach;
  }
  // The square roots and the division of the contact law, for all of them at once: in vector
  // registers they cost a quarter of what one pair at a time does, and the results are the
  // same (both are correctly rounded).
  const Metric* __restrict in = s.metric.data();
  Roots* __restrict to = s.roots.data();
#pragma omp simd
  for (std::size_t e = 0; e < count; ++e) {
    const double dist = std::sqrt(in[e].dist2);
    to[e] = {dist, 1.0 / dist, std::sqrt(std::max(in[e].reach - dist, 0.0))};
  }
  return count;
}

}  // namespace

void ForcePass::resize(const NeighbourList& list, std::size_t n) {
  m_grains = n;
  m_blocks = NeighbourList::blocks(n);
  const std::size_t spares = (m_blocks + 1) * NeighbourList::spare_stride;
  partial.resize(2 * m_blocks);  // pair and kinetic stress of each block
  sum.resize(n + spares);
  cross.assign(list.cross_slots.size() + spares, Sum{});
  // Results are recomputed; the previous overlap is kept in the list (it tells a new contact).
  pair_force.assign(list.pairs.size(), PairForce{});
}

void ForcePass::run(NeighbourList& list, const GrainView* view, const ContactLaw::Kernel& law_in,
                    const CellMotion& motion, std::size_t block_begin, std::size_t block_end,
                    bool& diverged, bool record) {
  static thread_local Scratch scratch;
  const Box box = motion.box;  // a copy: in registers, not reloaded after every store
  const ContactLaw::Kernel law = law_in;
  const double shear_velocity = motion.shear_rate * box.height();  // of the image above
  const double dilation_rate = motion.height_rate / box.height();
  const double dt = motion.dt;
  const std::size_t n = m_grains;
  Pair* pair = list.pairs.data();
  // Contact forces for the output, only where a frame may follow: the other steps write them
  // to one line of their own instead of streaming through the whole array.
  PairForce* out = pair_force.data();
  PairForce sink;
  Sum* to_grain = sum.data();
  Sum* to_slot = cross.data();
  fetch_far_views(list, view, block_begin, block_end);
  for (std::size_t block = block_begin; block < block_end; ++block) {
    const std::size_t first = block * grain_block, last = std::min(n, first + grain_block);
    const std::size_t spare = n + (block + 1) * NeighbourList::spare_stride;  // for later blocks
    for (std::size_t k = first; k < last; ++k) to_grain[k] = {};
    const std::size_t count =
        select_active(list, view, box, list.block_pair[block], list.block_pair[block + 1], scratch);
    // The block's cross slots hold last step's forces: a pair no longer touching adds 0.
    std::fill(to_slot + list.block_slot[block], to_slot + list.block_slot[block + 1], Sum{});
    // Pass 2: the contact law on the active pairs, in pair order, each force added at once to
    // i and, within the block, to j. Stress summed in registers and stored once per block.
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0;
    for (std::size_t e = 0; e < count; ++e) {
      const Active& c = scratch.active[e];
      Pair& q = pair[c.p];
      const GrainView& a = view[q.i];
      const GrainView& b = view[q.j];
      const Vec2 dr{c.dx, c.dy};
      const double reach = a.radius + b.radius;
      // Relative velocity of j's image: the image row moves with −row (γ̇H, 0), and the affine
      // dilation of the cell adds (0, Ḣ/H dr_y).
      const Vec2 frame_velocity{-c.row * shear_velocity, dilation_rate * dr.y};
      const double dist = scratch.roots[e].dist;
      const Vec2 n_ij = scratch.roots[e].inverse * dr;
      // The stored velocities are at t + dt/2. The slip over the step uses them (midpoint
      // rule); the dashpot needs dh/dt at t + dt, predicted with the last forces, or its lag of
      // dt/2 would cost a first-order error in the restitution.
      const double dh_dt = -dot(b.velocity_end - a.velocity_end + frame_velocity, n_ij);
      Vec2 force;
      double ft = 0.0, rate_response;
      if (!(scratch.metric[e].dist2 < reach * reach)) {
        // Opened during the last step: the spring is forgotten; not a contact for the output.
        q.xi = q.h = 0.0;
        force = law.opened_force(c.p, dist - reach, dh_dt, dt, rate_response) * n_ij;
      } else {
        const Vec2 t = perp(n_ij);
        const double h = reach - dist;
        const double slip = dot(b.velocity - a.velocity + frame_velocity, t) -
                            (a.omega * a.radius + b.omega * b.radius);
        const auto f = law.evaluate(c.p, h, scratch.roots[e].root_h, dh_dt, slip * dt, dt, q.h > 0, q.xi);
        force = f.normal_force * n_ij + f.tangential_force * t;
        ft = f.tangential_force;
        rate_response = f.rate_response;
        (record ? out[c.p] : sink) = {f.normal_force, ft};
        q.h = h;
        if (!std::isfinite(f.normal_force) || !std::isfinite(f.tangential_force) ||
            h > 0.5 * std::min(a.radius, b.radius)) {
          diverged = true;
          out[c.p] = {f.normal_force, ft};  // for check_divergence to name the pair
        }
      }
      to_slot[q.slot] = {force, ft};  // the spare slot if j is in this block
      Sum& to_i = to_grain[q.i];
      to_i.force -= force;
      to_i.ft += ft;
      Sum& to_j = to_grain[q.j < last ? q.j : spare];  // a select, not a branch
      to_j.force += force;
      to_j.ft += ft;
      s0 += force.x * dr.x; s1 += force.x * dr.y;
      s2 += force.y * dr.x; s3 += force.y * dr.y;
      // dh/dt holds −(Ḣ/H) r_y n_y of the dilation: σ_yy's response to Ḣ/H (rate_gain_sum).
      const double ny_ry = n_ij.y * dr.y;
      s4 += rate_response * ny_ry * ny_ry;
    }
    partial[block].sum = {s0, s1, s2, s3, s4};
  }
}

void ForcePass::check_divergence(const NeighbourList& list, const Grains& grains, std::int64_t step) const {
  for (std::size_t p = 0; p < list.pairs.size(); ++p) {
    const Pair& q = list.pairs[p];
    const std::uint32_t i = grains.original[q.i], j = grains.original[q.j];
    if (!std::isfinite(pair_force[p].fn) || !std::isfinite(pair_force[p].ft))
      throw Divergence(step, "non-finite force between grains " + std::to_string(i) + " and " +
                                 std::to_string(j));
    if (q.h > 0.5 * std::min(grains.radius[q.i], grains.radius[q.j]))
      throw Divergence(step, "overlap " + show(q.h) + " between grains " + std::to_string(i) +
                                 " and " + std::to_string(j) +
                                 " exceeds half the smaller radius (time step too large?)");
  }
}

void ForcePass::fetch_inbound(const NeighbourList& list, std::size_t begin, std::size_t end) const {
  const std::uint32_t limit = list.block_slot[begin];
  for (std::size_t b = begin; b < end; ++b)
    for (std::uint32_t e = list.inbound_offset[b];
         e < list.inbound_offset[b + 1] && list.block_inbound[e] < limit; ++e)
      touch(&cross[list.block_inbound[e]]);
}

double ForcePass::contact_sum(int c) const {
  double s = 0.0;
  for (std::size_t b = 0; b < m_blocks; ++b) s += partial[b].sum[c];
  return s;
}

void ForcePass::sum_stress(double* total, double* contact, double area) const {
  // Block order: the same sums on any number of threads. The kinetic sums follow the pair sums
  // in `partial`, so the total continues the contact part's sum.
  for (int c = 0; c < 4; ++c) {
    contact[c] = total[c] = contact_sum(c);
    for (std::size_t b = m_blocks; b < partial.size(); ++b) total[c] += partial[b].sum[c];
    total[c] /= area;
    contact[c] /= area;
  }
}

}  // namespace gs::sim
