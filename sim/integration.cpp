// The passes over the grains of velocity Verlet: the opening half kick and drift of a step,
// and the totals and closing half kick after its pair forces, alone or fused with the next
// step's opening. The fused pass and the separate ones (at the two ends of an advance) must
// give the same bits, or the results would depend on how a run is cut into batches between
// its outputs: a grain's opening is written once (open_grain), its closing once (grain_pass),
// and this file is compiled without contracting multiply-adds (sim/sources.cmake), which the
// compiler would otherwise fuse differently in each of the loops that inline them.
#include <algorithm>
#include <cmath>

#include "simulation.hpp"

namespace gs::sim {

Simulation::Opening Simulation::opening(const Box& to) const {
  const double dt = m_scales.dt, rate = m_scales.shear_rate;
  const double old_height = m_box.height(), new_height = to.height();
  const double raw_offset = m_box.offset() + rate * new_height * dt;  // as CellControl::next
  const auto wraps = static_cast<std::int64_t>(std::nearbyint((raw_offset - to.offset()) / to.length()));
  return {dt, 0.5 * dt, rate, new_height / old_height, 0.5 * (old_height - new_height),
          rate * new_height, new_height, wraps};
}

void Simulation::follow_offset_wrap(const Opening& o, std::size_t first, std::size_t last) {
  if (o.offset_wraps == 0) return;  // once in L / (γ̇ H dt) steps
  for (std::size_t k = first; k < last; ++k) m_grains.image[k].x += o.offset_wraps * m_grains.image[k].y;
}

inline void Simulation::open_grain(const Opening& o, const Box& cell, Vec2 v, double w, Vec2 r,
                                   double radius, Vec2 kick, double spin, GrainView& view,
                                   Vec2& displacement, Image& image, Moves& largest) {
  v += kick;
  w += spin;
  // Grains follow the cell affinely in y, and the mean shear flow with them.
  const double y_old = r.y;
  r.y *= o.scale;
  v.x += o.rate * ((r.y - y_old) + o.shift);
  // The displacement apart from the mean flow (shear and dilation), which sets how far pair
  // separations can have moved since the last rebuild (commit_drift).
  const Vec2 du = o.dt * Vec2{v.x - o.rate * (r.y - 0.5 * o.new_height), v.y};
  const Vec2 u = displacement + du;
  displacement = u;
  largest.since_rebuild2 = std::max(largest.since_rebuild2, norm2(u));
  largest.step2 = std::max(largest.step2, norm2(du));
  r += o.dt * v;
  if (!cell.contains(r)) {
    // Through a copy: passing r itself by reference would keep it in memory for every
    // grain, and the mixed-width stores and loads stall (a third of this loop's time).
    Vec2 wrapped = r;
    const Crossings crossed = cell.wrap(wrapped);
    v.x -= crossed.y * o.jump;  // Lees–Edwards velocity jump
    r = wrapped;
    image.x += crossed.x;
    image.y += crossed.y;
  }
  // The velocity at the end of the step, predicted with these forces, for the dashpot.
  view = {r, v, v + kick, w, radius};
}

Moves Simulation::drift(std::size_t first, std::size_t last, const Box& box) {
  const Opening o = opening(box);
  const Box cell = box;  // a copy, in registers
  // Raw, unaliased pointers: otherwise every store through one array reloads the others.
  GrainView* __restrict view = m_grains.view.data();
  const Vec2* __restrict force = m_grains.force.data();
  Vec2* __restrict peculiar = m_list.displacement.data();
  Image* __restrict image = m_grains.image.data();
  const double* __restrict torque = m_grains.torque.data();
  const Inertia* __restrict inertia = m_grains.inertia.data();
  Moves largest{0.0, 0.0};
  follow_offset_wrap(o, first, last);
  for (std::size_t k = first; k < last; ++k) {
    // Position, velocity and ω from the view, their home during a run (sync_from_grains.views).
    const GrainView& g = view[k];
    const Inertia& in = inertia[k];
    open_grain(o, cell, g.velocity, g.omega, g.position, g.radius, (o.half_dt * in.inverse_mass) * force[k],
               o.half_dt * in.inverse_inertia * torque[k], view[k], peculiar[k], image[k], largest);
  }
  return largest;
}

template <Simulation::Pass pass>
Moves Simulation::grain_pass(std::size_t block_begin, std::size_t block_end,
                                         const Box& next, bool record) {
  const Opening o = opening(next);
  const Box cell = next;  // a copy, in registers
  const double rate = o.rate, half_height = 0.5 * m_box.height();
  const std::size_t n = size(), blocks = NeighbourList::blocks(n);
  GrainView* __restrict view = m_grains.view.data();
  Vec2* __restrict peculiar = m_list.displacement.data();
  const Inertia* __restrict inertia = m_grains.inertia.data();
  const ForcePass::Sum* __restrict cross = m_forces.cross.data();
  const ForcePass::Sum* __restrict sum = m_forces.sum.data();
  const std::uint32_t* __restrict cross_offset = m_list.cross_offset.data();
  const std::uint32_t* __restrict cross_slots = m_list.cross_slots.data();
  Image* __restrict image = m_grains.image.data();
  Moves largest{0.0, 0.0};
  m_forces.fetch_inbound(m_list, block_begin, block_end);
  for (std::size_t block = block_begin; block < block_end; ++block) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    const std::size_t first = block * NeighbourList::grain_block, last = std::min(n, first + NeighbourList::grain_block);
    if constexpr (pass == Pass::close_and_open) follow_offset_wrap(o, first, last);
    for (std::size_t k = first; k < last; ++k) {
      Vec2 f = sum[k].force;
      double ft = sum[k].ft;
      for (std::uint32_t e = cross_offset[k]; e < cross_offset[k + 1]; ++e) {
        const ForcePass::Sum& c = cross[cross_slots[e]];
        f += c.force;
        ft += c.ft;
      }
      const GrainView& g = view[k];
      // Torque r_k × (force on k) is −r_k f_t for both grains of a pair (n × t = 1).
      const double torque = -g.radius * ft;
      if (record) {
        m_grains.force[k] = f;
        m_grains.torque[k] = torque;
      }
      const Inertia in = inertia[k];
      // The velocity and ω changes of a half kick, alike for the closing and the opening one.
      const Vec2 kick = (o.half_dt * in.inverse_mass) * f;
      const double spin = o.half_dt * in.inverse_inertia * torque;
      Vec2 v = g.velocity;
      double w = g.omega;
      if constexpr (pass != Pass::totals) {
        // The closing half kick: the full-step velocity, for the kinetic stress.
        v += kick;
        w += spin;
      }
      const Vec2 dv{v.x - rate * (g.position.y - half_height), v.y};
      s0 += in.mass * dv.x * dv.x; s1 += in.mass * dv.x * dv.y;
      s2 += in.mass * dv.y * dv.x; s3 += in.mass * dv.y * dv.y;
      if constexpr (pass == Pass::close_and_open) {
        open_grain(o, cell, v, w, g.position, g.radius, kick, spin, view[k], peculiar[k], image[k], largest);
      } else if constexpr (pass == Pass::close) {
        view[k].velocity = v;
        view[k].omega = w;
      }
    }
    m_forces.partial[blocks + block].sum = {s0, s1, s2, s3};
  }
  return largest;
}

template Moves Simulation::grain_pass<Simulation::Pass::totals>(std::size_t, std::size_t,
                                                                             const Box&, bool);
template Moves Simulation::grain_pass<Simulation::Pass::close>(std::size_t, std::size_t,
                                                                            const Box&, bool);
template Moves Simulation::grain_pass<Simulation::Pass::close_and_open>(
    std::size_t, std::size_t, const Box&, bool);

}  // namespace gs::sim
