#include "simulation.hpp"

#include "observables.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>

#include "error.hpp"
#include "team.hpp"

namespace gs::sim {

namespace {
}  // namespace

Simulation::Simulation(const SimParameters& parameters)
    : Simulation(parameters, random_deposition(parameters)) {}

Simulation::Simulation(const SimParameters& parameters, const Frame& start) : m_parameters(parameters) {
  m_parameters.validate();
  start.validate();
  m_parameters.grains = static_cast<std::int64_t>(start.size());
  m_box = start.box;
  m_grains.position = start.position;
  m_grains.velocity = start.velocity;
  m_grains.omega = start.angular_velocity;
  m_grains.radius = start.radius;
  m_grains.mass = start.mass;
  m_grains.id = start.id;
  // A start frame's image counts continue (a run from another run's frame); none is a start.
  m_grains.image = start.image.empty() ? std::vector<Image>(start.size()) : start.image;
  m_grains.original.resize(start.size());
  for (std::size_t k = 0; k < start.size(); ++k) m_grains.original[k] = static_cast<std::uint32_t>(k);
  initialise_derived();
  rebuild_pairs();
  compute_forces();
}

void Simulation::initialise_derived() {
  m_grains.set_inertia();
  // The lightest pair sets t_c: its collision is the shortest.
  const double lightest = *std::min_element(m_grains.mass.begin(), m_grains.mass.end());
  m_scales = contact_scales(m_parameters, 0.5 * lightest);
  if (!(m_scales.dt < m_scales.stability_limit))
    throw ParameterError("time_step", "the time step dt/t_c = " + show(m_parameters.time_step) +
                                          " gives dt = " + show(m_scales.dt) +
                                          " above the stability bound 2/omega_max = " +
                                          show(m_scales.stability_limit) + " (dt/t_c < " +
                                          show(m_scales.stability_limit / m_scales.collision_time) + ")");
  m_law = ContactLaw::of(m_parameters, m_scales);
  m_control = CellControl(m_parameters.pressure_damping, m_scales.shear_rate, m_scales.dt);
  const double max_radius = *std::max_element(m_grains.radius.begin(), m_grains.radius.end());
  const double reach = 2.0 * max_radius + m_parameters.skin;
  m_list = NeighbourList(m_parameters.skin, reach);
  const bool fits = 3.0 * reach <= m_box.length() && 3.0 * reach <= m_box.height();
  // A skin beyond the grains' own size is what a too small cell then comes from: name it.
  if (!fits && m_parameters.skin > 2.0 * max_radius)
    throw ParameterError("skin", "a skin of " + show(m_parameters.skin) + " makes the neighbour search need 3 (d_max + skin) = " +
                                     show(3.0 * reach) + " each way, more than the cell " + show(m_box.length()) + " x " +
                                     show(m_box.height()) + " (the default skin is 0.3 d)");
  if (!fits)
    throw ParameterError("grains", "the cell " + show(m_box.length()) + " x " + show(m_box.height()) +
                                       " is too small for the neighbour search (needs 3 (d_max + skin) = " +
                                       show(3.0 * reach) + " each way); more grains are needed");
}

void Simulation::adopt_list() {
  m_law.prepare(m_list.pairs, m_grains);
  m_forces.resize(m_list, size());
}

void Simulation::rebuild_pairs() {
  m_list.rebuild(m_grains, m_box, m_step, m_scales.dt);
  adopt_list();
}

void Simulation::compute_forces() {
  const std::size_t blocks = NeighbourList::blocks(size());
  bool diverged = false;
  m_forces.run(m_list, m_grains.view.data(), m_law.kernel(), motion(), 0, blocks, diverged, true);
  grain_pass<Pass::totals>(0, blocks, m_box, true);
  if (diverged) m_forces.check_divergence(m_list, m_grains, m_step);
  m_forces.sum_stress(m_stress, m_contact_stress, m_box.area());
  m_rate_gain = m_forces.rate_gain_sum() / m_box.area();
  m_kinetic_before = m_stress[3] - m_contact_stress[3];  // no step before: the same one
}

void Simulation::finish_step() {
  ++m_step;
  m_time += m_scales.dt;
  m_strain += m_scales.shear_rate * m_scales.dt;
}

// --- an advance ------------------------------------------------------------------------------
//
// One parallel region for all the steps; every phase works on fixed blocks of grains (the
// thread's share of them), so the results do not depend on the number of threads. A step is
// three phases between barriers: the rebuild decision (thread 0), the pair forces, and one pass
// over the grains that closes the step and opens the next (grain_pass); only the first step of
// the advance is opened alone (drift) and the last closed alone. The pressure control of a
// step reads the contact σ_yy of the last step and the kinetic σ_yy of the step before it:
// grain_pass computes the kinetic part in the same pass as the drift it steers.

/// What one thread carries between the phases.
struct Simulation::Thread {
  int t;
  std::int64_t start;  ///< the step count at the start of the advance
  bool& rebuild;       ///< shared: written by thread 0 before a barrier, read after it
  double kinetic_before, kinetic_last;
  double height_rate;
  Box box;  ///< the cell the next step opens into
};

void Simulation::advance(std::int64_t steps) {
  if (steps <= 0) return;
  Team team(NeighbourList::blocks(size()), m_share);
  bool rebuild = false;
#pragma omp parallel num_threads(team.size())
  {
    Thread me{omp_get_thread_num(), m_step, rebuild, m_kinetic_before,
              m_stress[3] - m_contact_stress[3], m_height_rate, m_box};
    run_thread(team, me, steps);
  }
  m_grains.sync_from_views();
  m_share = team.shares();
  team.rethrow();
  if (team.any_diverged()) m_forces.check_divergence(m_list, m_grains, m_step);
}

void Simulation::run_thread(Team& team, Thread& me, std::int64_t steps) {
  const int t = me.t;
  bool opened = open_advance(team, me);
  for (std::int64_t s = 0; opened && s < steps; ++s) {
    // Every share has drifted: in open_advance, or in the pass at the end of the last step,
    // whose barrier also serves this step.
    if (s == 0) team.wait();
    if (!decide_rebuild(team, me)) break;
    if (me.rebuild && !rebuild_together(team, t)) break;
    bool mine = false;
    const double clock = team.now();
    m_forces.run(m_list, m_grains.view.data(), m_law.kernel(), motion(), team.first(t), team.last(t),
                 mine, s + 1 == steps);
    team.set_diverged(t, mine);
    team.add_busy(t, team.now() - clock);
    team.wait();
    if (team.any_diverged()) break;  // after the region, check_divergence names the pair
    opened = close_step(team, me, s, steps);
  }
}

bool Simulation::open_advance(Team& team, Thread& me) {
  bool opened = true;
  try {
    me.box = m_control.next(m_box, m_contact_stress[3] + me.kinetic_before, m_rate_gain, me.start,
                            me.height_rate);
  } catch (...) {
    team.keep(std::current_exception(), me.t);  // every thread computes the same box
    opened = false;
  }
  const double clock = team.now();
  if (opened) {
    const std::size_t first = team.first(me.t) * NeighbourList::grain_block;
    const std::size_t last = std::min(size(), team.last(me.t) * NeighbourList::grain_block);
    team.largest(me.t) = drift(first, last, me.box);  // later steps are opened by grain_pass
  }
  team.add_busy(me.t, team.now() - clock);
  return opened;
}

bool Simulation::decide_rebuild(Team& team, Thread& me) {
  if (me.t == 0) {
    try {
      me.rebuild = m_list.after_drift(m_box, me.box, team.largest(), m_scales.shear_rate, m_scales.dt);
      m_box = me.box;
      m_height_rate = me.height_rate;
      if (me.rebuild) {
        m_grains.sync_from_views();
        m_list.begin_rebuild(m_grains, m_box, m_step, m_scales.dt);
      }
    } catch (...) {
      team.stop(std::current_exception());
    }
  }
  team.wait();
  return !team.failed();
}

bool Simulation::rebuild_together(Team& team, int t) {
  // The candidate search on all threads, the rest of the rebuild on one.
  const std::size_t chunks = m_list.search_chunks(), threads = static_cast<std::size_t>(team.size());
  const std::size_t u = static_cast<std::size_t>(t);
  m_list.search(m_grains, m_box, chunks * u / threads, chunks * (u + 1) / threads);
  team.wait();
  if (t == 0) {
    try {
      m_list.end_rebuild(m_grains, m_box);
      adopt_list();
    } catch (...) {  // nothing may leave the parallel region but through the team
      team.stop(std::current_exception());
    }
  }
  team.wait();
  return !team.failed();
}

bool Simulation::close_step(Team& team, Thread& me, std::int64_t s, std::int64_t steps) {
  const int t = me.t;
  // The next step's cell, from this step's contact stress (the sum sum_stress takes).
  bool opened = s + 1 < steps;
  const double area = m_box.area();  // this step's, before thread 0 commits the next
  const double rate_gain = m_forces.rate_gain_sum() / area;
  if (opened) {
    try {
      me.box = m_control.next(m_box, m_forces.contact_sum(3) / area + me.kinetic_last, rate_gain,
                              me.start + s + 1, me.height_rate);
    } catch (...) {
      team.keep(std::current_exception(), t);
      opened = false;  // this step is still closed, then all threads stop
    }
  }
  const double clock = team.now();
  if (opened) team.largest(t) = grain_pass<Pass::close_and_open>(team.first(t), team.last(t), me.box, false);
  else grain_pass<Pass::close>(team.first(t), team.last(t), m_box, true);
  team.add_busy(t, team.now() - clock);
  team.wait();
  double total[4], contact[4];
  m_forces.sum_stress(total, contact, area);
  me.kinetic_before = me.kinetic_last;
  me.kinetic_last = total[3] - contact[3];
  if (t == 0) {
    std::copy(total, total + 4, m_stress);
    std::copy(contact, contact + 4, m_contact_stress);
    m_rate_gain = rate_gain;
    m_kinetic_before = me.kinetic_before;
    finish_step();
  }
  if (opened && team.balance_due(me.start + s + 1)) {
    team.wait();  // everyone has read the busy times before thread 0 moves the shares
    if (t == 0) team.balance();
    team.wait();
  }
  return opened;
}

// --- output ----------------------------------------------------------------------------------

Frame Simulation::frame() const {
  Frame f;
  f.step = m_step;
  f.time = m_time;
  f.strain = m_strain;
  f.box = m_box;
  f.position = m_grains.original_order(m_grains.position);
  f.velocity = m_grains.original_order(m_grains.velocity);
  f.angular_velocity = m_grains.original_order(m_grains.omega);
  f.radius = m_grains.original_order(m_grains.radius);
  f.mass = m_grains.original_order(m_grains.mass);
  f.id = m_grains.original_order(m_grains.id);
  f.image = m_grains.original_order(m_grains.image);
  // Contacts in original indices, i < j, sorted. Swapping i and j flips n and t together, so
  // f_n and the tangential component keep their values.
  struct Row { std::uint32_t i, j; std::size_t p; };
  std::vector<Row> rows;
  const auto& pairs = m_list.pairs;
  for (std::size_t p = 0; p < pairs.size(); ++p)
    if (pairs[p].h > 0) {
      const std::uint32_t a = m_grains.original[pairs[p].i], b = m_grains.original[pairs[p].j];
      rows.push_back({std::min(a, b), std::max(a, b), p});
    }
  std::sort(rows.begin(), rows.end(), [](const Row& u, const Row& v) { return u.i != v.i ? u.i < v.i : u.j < v.j; });
  f.contacts.reserve(rows.size());
  for (const Row& r : rows)
    f.contacts.push_back(r.i, r.j, m_forces.pair_force[r.p].fn, m_forces.pair_force[r.p].ft, pairs[r.p].h);
  return f;
}

Observables Simulation::observe() const {
  Observables o;
  o.step = m_step;
  o.time = m_time;
  o.strain = m_strain;
  // Kinetic part recomputed in this order; the contact part is the last force evaluation's.
  const double rate = m_scales.shear_rate, half_height = 0.5 * m_box.height();
  GrainSums sums;  // lib/observables.hpp, as an imported frame's
  const Grains& g = m_grains;
  for (std::size_t k = 0; k < size(); ++k) sums.add(g.position[k], g.velocity[k], g.mass[k], g.radius[k], rate, half_height);
  std::size_t contacts = 0;
  for (const Pair& q : m_list.pairs)
    if (q.h > 0) ++contacts;
  for (int c = 0; c < 4; ++c) o.stress[c] = m_contact_stress[c] + sums.kinetic[c] / m_box.area();
  o.pressure = o.stress[3];
  o.solid_fraction = solid_fraction(sums, m_box);
  o.height = m_box.height();
  o.coordination = coordination(contacts, size());
  o.kinetic_energy = sums.energy;
  return o;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::brute_force_pairs() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  const auto position = positions();
  const auto radius = radii();
  for (std::uint32_t i = 0; i < size(); ++i)
    for (std::uint32_t j = i + 1; j < size(); ++j) {
      // Search the images explicitly rather than trusting the minimum image.
      double best = 1e300;
      m_box.for_each_image(2, 2, [&](ImageShift t) {
        best = std::min(best, norm2(m_box.image(position[j], t) - position[i]));
      });
      const double cutoff = radius[i] + radius[j] + m_parameters.skin;
      if (best < cutoff * cutoff) out.emplace_back(i, j);
    }
  return out;
}

}  // namespace gs::sim
