#include "simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <numbers>
#include <random>

#include "error.hpp"

namespace gs::sim {

namespace {

constexpr double pi = std::numbers::pi;
/// Fixed block length of reductions: sums do not depend on the thread count.
constexpr std::size_t reduction_block = 512;

}  // namespace

Simulation::Simulation(const SimParameters& parameters) : m_parameters(parameters) {
  m_parameters.validate();
  random_start();
  initialise_derived();
  rebuild_pairs();
  compute_forces(false);
}

Simulation::Simulation(const SimParameters& parameters, const Frame& start)
    : m_parameters(parameters) {
  m_parameters.validate();
  start.validate();
  if (static_cast<std::int64_t>(start.size()) != m_parameters.grains)
    m_parameters.grains = static_cast<std::int64_t>(start.size());
  m_box = start.box;
  m_position = start.position;
  m_velocity = start.velocity;
  m_omega = start.angular_velocity;
  m_radius = start.radius;
  m_mass = start.mass;
  m_id = start.id;
  m_original.resize(m_position.size());
  for (std::size_t k = 0; k < m_original.size(); ++k) m_original[k] = static_cast<std::uint32_t>(k);
  m_strain = 0.0;
  initialise_derived();
  rebuild_pairs();
  compute_forces(false);
}

void Simulation::initialise_derived() {
  const std::size_t n = m_position.size();
  m_inverse_mass.resize(n);
  m_inverse_inertia.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    m_inverse_mass[k] = 1.0 / m_mass[k];
    m_inverse_inertia[k] = 1.0 / (0.5 * m_mass[k] * m_radius[k] * m_radius[k]);  // disk
  }
  m_force.assign(n, Vec2{});
  m_torque.assign(n, 0.0);
  // The lightest pair sets t_c: its collision is the shortest.
  const double lightest = *std::min_element(m_mass.begin(), m_mass.end());
  m_scales = contact_scales(m_parameters, 0.5 * lightest);
  if (!(m_scales.dt < m_scales.stability_limit))
    throw UsageError("--time-step " + show(m_parameters.time_step) + " gives dt = " +
                     show(m_scales.dt) + " above the stability bound 2/omega_max = " +
                     show(m_scales.stability_limit) + " (dt/t_c < " +
                     show(m_scales.stability_limit / m_scales.collision_time) + ")");
  m_law = {m_parameters.stiffness, m_parameters.stiffness * m_parameters.stiffness_ratio,
           m_parameters.friction};
  const double max_radius = *std::max_element(m_radius.begin(), m_radius.end());
  const double reach = 2.0 * max_radius + m_parameters.skin;
  // Shear margin of the pairs across the Lees–Edwards boundary: 5 % of H (at least one
  // diameter) lists about 5 % more pairs and cuts shear-driven rebuilds about tenfold.
  m_shear_margin = std::min(std::max(1.0, 0.05 * m_box.height()), 0.25 * m_box.length());
  if (!(3.0 * reach <= m_box.length()) || !(3.0 * reach <= m_box.height()))
    throw UsageError("the cell " + show(m_box.length()) + " x " + show(m_box.height()) +
                     " is too small for the neighbour search (needs 3 (d_max + skin) = " +
                     show(3.0 * reach) + " each way); use more --grains");
}

void Simulation::random_start() {
  const auto n = static_cast<std::size_t>(m_parameters.grains);
  std::mt19937_64 rng(m_parameters.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  m_radius.resize(n);
  double area = 0.0;
  for (auto& r : m_radius) {
    const double d = m_parameters.diameter_min +
                     (m_parameters.diameter_max - m_parameters.diameter_min) * uniform(rng);
    r = 0.5 * d;
    area += pi * r * r;
  }
  // Largest first: random sequential deposition then reaches ν = 0.5 without jamming.
  std::sort(m_radius.begin(), m_radius.end(), std::greater<>());
  // Uniform density chosen so that the mean mass is exactly m = 1.
  const double density = static_cast<double>(n) / area;
  m_mass.resize(n);
  for (std::size_t k = 0; k < n; ++k) m_mass[k] = density * pi * m_radius[k] * m_radius[k];
  // L from the aspect ratio at the expected dense solid fraction 0.8; H from the dilute start.
  const double length = std::sqrt(area / 0.8 * m_parameters.aspect_ratio);
  const double height = area / (m_parameters.initial_solid_fraction * length);
  m_box = Box(length, height, 0.0);
  // Random sequential deposition without contact, on a grid of cells at least d_max wide.
  const double cell = m_parameters.diameter_max;
  const int nx = std::max(1, static_cast<int>(length / cell));
  const int ny = std::max(1, static_cast<int>(height / cell));
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx) * ny);
  m_position.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const Vec2 r{uniform(rng) * length, uniform(rng) * height};
      const int cx = std::min(nx - 1, static_cast<int>(r.x / length * nx));
      const int cy = std::min(ny - 1, static_cast<int>(r.y / height * ny));
      bool free = true;
      for (int dy = -1; dy <= 1 && free; ++dy)
        for (int dx = -1; dx <= 1 && free; ++dx) {
          const auto& bin = grid[static_cast<std::size_t>(((cy + dy + ny) % ny) * nx + (cx + dx + nx) % nx)];
          for (std::uint32_t other : bin)
            if (norm2(m_box.minimum_image(m_position[other] - r)) <
                (m_radius[k] + m_radius[other]) * (m_radius[k] + m_radius[other])) {
              free = false;
              break;
            }
        }
      if (free) {
        m_position[k] = r;
        grid[static_cast<std::size_t>(cy * nx + cx)].push_back(static_cast<std::uint32_t>(k));
        placed = true;
      }
    }
    if (!placed)
      throw UsageError("cannot deposit grain " + std::to_string(k) + " without contact at solid "
                       "fraction " + show(m_parameters.initial_solid_fraction));
  }
  const double rate = m_parameters.inertial_number;
  m_velocity.resize(n);
  m_omega.assign(n, -0.5 * rate);  // the mean spin of simple shear
  for (std::size_t k = 0; k < n; ++k) m_velocity[k] = {rate * (m_position[k].y - 0.5 * height), 0.0};
  m_id.resize(n);
  m_original.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    m_id[k] = static_cast<std::int64_t>(k);
    m_original[k] = static_cast<std::uint32_t>(k);
  }
}

// --- neighbour list --------------------------------------------------------------------------

void Simulation::sort_spatially(const std::vector<std::uint32_t>& order) {
  auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = copy[order[k]];
  };
  permute(m_position);
  permute(m_velocity);
  permute(m_force);
  permute(m_omega);
  permute(m_torque);
  permute(m_radius);
  permute(m_mass);
  permute(m_inverse_mass);
  permute(m_inverse_inertia);
  permute(m_id);
  permute(m_original);
}

void Simulation::rebuild_pairs() {
  const std::size_t n = size();
  const double max_radius = *std::max_element(m_radius.begin(), m_radius.end());
  const double reach = 2.0 * max_radius + m_parameters.skin;
  const double length = m_box.length(), height = m_box.height();
  if (!(3.0 * reach <= length) || !(3.0 * reach <= height))
    throw Divergence(m_step, "the cell (" + show(length) + " x " + show(height) +
                                 ") became smaller than 3 interaction ranges");
  // Springs and previous overlaps of the old list, keyed by the grains' original indices so
  // that they survive the reordering below.
  auto key = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t x = m_original[a], y = m_original[b];
    return x < y ? (x << 32) | y : (y << 32) | x;
  };
  struct History { std::uint64_t key; double xi, h; };
  std::vector<History> history;
  for (std::size_t p = 0; p < m_pair_i.size(); ++p)
    if (m_pair_xi[p] != 0.0 || m_pair_h[p] > 0.0)
      history.push_back({key(m_pair_i[p], m_pair_j[p]), m_pair_xi[p], m_pair_h[p]});
  std::sort(history.begin(), history.end(), [](const History& u, const History& v) { return u.key < v.key; });

  const int nx = static_cast<int>(length / reach), ny = static_cast<int>(height / reach);
  const double wx = length / nx, wy = height / ny;
  std::vector<std::uint32_t> cell_start(static_cast<std::size_t>(nx) * ny + 1, 0), cell_of(n), order(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int cx = std::min(nx - 1, static_cast<int>(m_position[k].x / wx));
    const int cy = std::min(ny - 1, static_cast<int>(m_position[k].y / wy));
    cell_of[k] = static_cast<std::uint32_t>(cy * nx + cx);
    ++cell_start[cell_of[k] + 1];
  }
  for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order[fill[cell_of[k]]++] = static_cast<std::uint32_t>(k);
  }
  // Grains of a cell become contiguous in memory (the cache locality the pair loop needs).
  sort_spatially(order);
  for (std::size_t c = 0; c + 1 < cell_start.size(); ++c)
    for (std::uint32_t k = cell_start[c]; k < cell_start[c + 1]; ++k) cell_of[k] = static_cast<std::uint32_t>(c);

  // Candidates j > i from the three rows around i; across the top (bottom) boundary the row of
  // images is shifted by +δ (−δ), so the x range of cells to visit moves with it. Pairs across
  // that boundary also move apart by the change of δ, which the displacements do not see; they
  // are listed within a window widened by m_shear_margin along x, so that shear alone forces a
  // rebuild only once δ has moved by skin + margin (see kick_and_drift).
  const double margin = m_shear_margin;
  const std::size_t chunk = 1024, chunks = (n + chunk - 1) / chunk;
  std::vector<std::vector<std::uint32_t>> chunk_i(chunks), chunk_j(chunks);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c0 = 0; c0 < chunks; ++c0) {
    std::vector<std::uint32_t> mine;
    for (std::size_t i = c0 * chunk; i < std::min(n, (c0 + 1) * chunk); ++i) {
      const Vec2 ri = m_position[i];
      const int cy = static_cast<int>(cell_of[i]) / nx;
      mine.clear();
      for (int dy = -1; dy <= 1; ++dy) {
        int row = cy + dy;
        double shift = 0.0;
        if (row == ny) { row = 0; shift = m_box.offset(); }
        if (row == -1) { row = ny - 1; shift = -m_box.offset(); }
        const bool across = row != cy + dy;
        const double widen = across ? margin : 0.0;
        // Image x = x_j + shift must lie within reach (+ margin across) of x_i.
        const int first = static_cast<int>(std::floor((ri.x - shift - reach - widen) / wx));
        const int last = static_cast<int>(std::floor((ri.x - shift + reach + widen) / wx));
        for (int c = first; c <= last && c < first + nx; ++c) {
          const int cx = ((c % nx) + nx) % nx;
          const std::size_t bin = static_cast<std::size_t>(row * nx + cx);
          for (std::uint32_t j = cell_start[bin]; j < cell_start[bin + 1]; ++j) {
            if (j <= i) continue;
            const double cutoff = m_radius[i] + m_radius[j] + m_parameters.skin;
            int image_row;
            Vec2 d = m_box.minimum_image_in_cell(m_position[j] - ri, image_row);
            if (image_row != 0) d.x = std::max(0.0, std::abs(d.x) - margin);
            if (norm2(d) < cutoff * cutoff) mine.push_back(j);
          }
        }
      }
      std::sort(mine.begin(), mine.end());
      mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
      for (std::uint32_t j : mine) {
        chunk_i[c0].push_back(static_cast<std::uint32_t>(i));
        chunk_j[c0].push_back(j);
      }
    }
  }
  std::size_t total = 0;
  for (const auto& c : chunk_i) total += c.size();
  m_pair_i.clear();
  m_pair_j.clear();
  m_pair_i.reserve(total);
  m_pair_j.reserve(total);
  for (std::size_t c0 = 0; c0 < chunks; ++c0) {
    m_pair_i.insert(m_pair_i.end(), chunk_i[c0].begin(), chunk_i[c0].end());
    m_pair_j.insert(m_pair_j.end(), chunk_j[c0].begin(), chunk_j[c0].end());
  }
  m_pair_xi.assign(total, 0.0);
  m_pair_h.assign(total, 0.0);
  for (std::size_t p = 0; p < total; ++p) {
    const std::uint64_t k = key(m_pair_i[p], m_pair_j[p]);
    const auto it = std::lower_bound(history.begin(), history.end(), k,
                                     [](const History& u, std::uint64_t v) { return u.key < v; });
    if (it != history.end() && it->key == k) {
      m_pair_xi[p] = it->xi;
      m_pair_h[p] = it->h;
    }
  }
  finish_pairs();
}

void Simulation::finish_pairs() {
  const std::size_t n = size();
  const std::size_t pairs = m_pair_i.size();
  m_pair_constants.resize(pairs);
  const double kn = m_parameters.stiffness;
  for (std::size_t p = 0; p < pairs; ++p) {
    const std::uint32_t i = m_pair_i[p], j = m_pair_j[p];
    const double reduced = m_mass[i] * m_mass[j] / (m_mass[i] + m_mass[j]);
    const double dij = 4.0 * m_radius[i] * m_radius[j] / (m_radius[i] + m_radius[j]);
    m_pair_constants[p] = {2.0 * m_scales.damping_ratio * std::sqrt(reduced * kn),
                           m_scales.surface_energy * std::sqrt(2.0 * dij)};
  }
  m_pair_force.assign(pairs, Vec2{});
  m_pair_fn.assign(pairs, 0.0);
  m_pair_ft.assign(pairs, 0.0);
  m_pair_h.resize(pairs, 0.0);  // kept: the previous overlap tells a new contact
  // Per-grain pair lists in pair order; bit 31 marks "this grain is j".
  m_grain_offset.assign(n + 1, 0);
  for (std::size_t p = 0; p < pairs; ++p) {
    ++m_grain_offset[m_pair_i[p] + 1];
    ++m_grain_offset[m_pair_j[p] + 1];
  }
  for (std::size_t k = 1; k <= n; ++k) m_grain_offset[k] += m_grain_offset[k - 1];
  m_grain_pairs.resize(2 * pairs);
  std::vector<std::uint32_t> fill(m_grain_offset.begin(), m_grain_offset.end() - 1);
  for (std::size_t p = 0; p < pairs; ++p) {
    m_grain_pairs[fill[m_pair_i[p]]++] = static_cast<std::uint32_t>(p);
    m_grain_pairs[fill[m_pair_j[p]]++] = static_cast<std::uint32_t>(p) | 0x80000000u;
  }
  m_reference = m_position;
  m_lattice_drift = 0.0;
  m_shear_drift = 0.0;
  ++m_rebuilds;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::neighbour_pairs() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t p = 0; p < m_pair_i.size(); ++p) {
    const std::uint32_t a = m_original[m_pair_i[p]], b = m_original[m_pair_j[p]];
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::brute_force_pairs() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  const auto position = positions();
  const auto radius = radii();
  const Vec2 a{m_box.length(), 0.0}, b{m_box.offset(), m_box.height()};
  for (std::uint32_t i = 0; i < size(); ++i)
    for (std::uint32_t j = i + 1; j < size(); ++j) {
      // Search the images explicitly rather than trusting the minimum image; images in the
      // rows above and below count within the x-widened window of the shear margin.
      double best = 1e300;
      for (int u = -2; u <= 2; ++u)
        for (int v = -2; v <= 2; ++v) {
          Vec2 d = position[j] - position[i] + double(u) * a + double(v) * b;
          if (v != 0) d.x = std::max(0.0, std::abs(d.x) - m_shear_margin);
          best = std::min(best, norm2(d));
        }
      const double cutoff = radius[i] + radius[j] + m_parameters.skin;
      if (best < cutoff * cutoff) out.emplace_back(i, j);
    }
  return out;
}

// --- forces ----------------------------------------------------------------------------------

void Simulation::compute_forces(bool kick) {
  const std::size_t pairs = m_pair_i.size();
  const double shear_velocity = m_scales.shear_rate * m_box.height();  // of the image above
  const double dilation_rate = m_height_rate / m_box.height();
  const double dt = m_scales.dt, half_dt = 0.5 * dt;
  const std::size_t pair_blocks = (pairs + reduction_block - 1) / reduction_block;
  const std::size_t n = size();
  const std::size_t grain_blocks = (n + reduction_block - 1) / reduction_block;
  m_partial.resize(pair_blocks + grain_blocks);  // every block is written below
  bool diverged = false;
  // Pair forces, in fixed blocks so that the contact stress sums the same way on any number of
  // threads.
  // One parallel region for both loops: at N = 1000 a step lasts tens of microseconds, and
  // each fork and join costs a measurable part of it.
  const double rate = m_scales.shear_rate, half_height = 0.5 * m_box.height();
#pragma omp parallel reduction(|| : diverged)
  {
#pragma omp for schedule(static)
  for (std::size_t block = 0; block < pair_blocks; ++block) {
    // Summed in registers and stored once per block: the same order of additions as before,
    // without a store per pair into an array that the threads share.
    std::array<double, 4> stress{0.0, 0.0, 0.0, 0.0};
    const std::size_t end = std::min(pairs, (block + 1) * reduction_block);
    for (std::size_t p = block * reduction_block; p < end; ++p) {
      const std::uint32_t i = m_pair_i[p], j = m_pair_j[p];
      int row = 0;
      const Vec2 dr = m_box.minimum_image_in_cell(m_position[j] - m_position[i], row);
      const double reach = m_radius[i] + m_radius[j];
      const double dist2 = norm2(dr);
      const bool touching_before = m_pair_h[p] > 0;
      if (!(dist2 < reach * reach)) {
        if (!touching_before) {
          if (m_pair_force[p].x != 0.0 || m_pair_force[p].y != 0.0) m_pair_force[p] = {};
          continue;
        }
        m_pair_xi[p] = 0.0;  // the contact opened: its spring is forgotten
        m_pair_fn[p] = m_pair_ft[p] = m_pair_h[p] = 0.0;
        // Opened during the last step: the dashpot impulse of the part of this window the
        // contact still filled (ContactLaw::dashpot_weight). Not a contact for the output.
        const double dist = std::sqrt(dist2);
        const Vec2 n_ij = (1.0 / dist) * dr;
        const Vec2 dv = m_velocity[j] - m_velocity[i] +
                        Vec2{-row * shear_velocity, dilation_rate * dr.y} +
                        half_dt * (m_inverse_mass[j] * m_force[j] - m_inverse_mass[i] * m_force[i]);
        const double dh_dt = -dot(dv, n_ij);
        const double fn = ContactLaw::opened_weight(dist - reach, dh_dt, dt) *
                          m_pair_constants[p].damping * dh_dt;
        m_pair_force[p] = fn * n_ij;
        stress[0] += fn * n_ij.x * dr.x; stress[1] += fn * n_ij.x * dr.y;
        stress[2] += fn * n_ij.y * dr.x; stress[3] += fn * n_ij.y * dr.y;
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec2 n_ij = (1.0 / dist) * dr, t = perp(n_ij);
      const double h = reach - dist;
      // Relative velocity of j's image: the image row moves with −row (γ̇H, 0), and the affine
      // dilation of the cell adds (0, Ḣ/H dr_y).
      const Vec2 dv = m_velocity[j] - m_velocity[i] + Vec2{-row * shear_velocity, dilation_rate * dr.y};
      // The stored velocities are at t + dt/2 (velocity Verlet). The slip over the step uses them
      // (midpoint rule); the dashpot needs dh/dt at t + dt, predicted with the last forces, or
      // its lag of dt/2 would cost a first-order error in the restitution.
      const Vec2 dv_end = dv + half_dt * (m_inverse_mass[j] * m_force[j] - m_inverse_mass[i] * m_force[i]);
      const double dh_dt = -dot(dv_end, n_ij);
      const double slip = dot(dv, t) - (m_omega[i] * m_radius[i] + m_omega[j] * m_radius[j]);
      const auto f = m_law.evaluate(m_pair_constants[p], h, dh_dt, slip * dt, dt, touching_before,
                                    m_pair_xi[p]);
      const Vec2 force = f.normal_force * n_ij + f.tangential_force * t;
      m_pair_force[p] = force;
      m_pair_fn[p] = f.normal_force;
      m_pair_ft[p] = f.tangential_force;
      m_pair_h[p] = h;
      stress[0] += force.x * dr.x; stress[1] += force.x * dr.y;
      stress[2] += force.y * dr.x; stress[3] += force.y * dr.y;
      if (!std::isfinite(f.normal_force) || !std::isfinite(f.tangential_force) ||
          h > 0.5 * std::min(m_radius[i], m_radius[j]))
        diverged = true;
    }
    m_partial[block] = stress;
  }
  // Per-grain sums in pair order, the closing half kick, and the kinetic stress (after the
  // pair loop's implicit barrier, in the same parallel region).
#pragma omp for schedule(static)
  for (std::size_t block = 0; block < grain_blocks; ++block) {
    std::array<double, 4> stress{0.0, 0.0, 0.0, 0.0};
    const std::size_t end = std::min(n, (block + 1) * reduction_block);
    for (std::size_t k = block * reduction_block; k < end; ++k) {
      Vec2 f{};
      double torque = 0.0;
      for (std::uint32_t e = m_grain_offset[k]; e < m_grain_offset[k + 1]; ++e) {
        const std::uint32_t tagged = m_grain_pairs[e];
        const std::uint32_t p = tagged & 0x7FFFFFFFu;
        // Torque r_k × (force on k) is −r_k f_t for both grains of a pair (n × t = 1).
        if (tagged & 0x80000000u) f += m_pair_force[p];
        else f -= m_pair_force[p];
        torque -= m_radius[k] * m_pair_ft[p];
      }
      m_force[k] = f;
      m_torque[k] = torque;
      if (kick) {
        m_velocity[k] += (half_dt * m_inverse_mass[k]) * f;
        m_omega[k] += half_dt * m_inverse_inertia[k] * torque;
      }
      const Vec2 dv{m_velocity[k].x - rate * (m_position[k].y - half_height), m_velocity[k].y};
      const double m = m_mass[k];
      stress[0] += m * dv.x * dv.x; stress[1] += m * dv.x * dv.y;
      stress[2] += m * dv.y * dv.x; stress[3] += m * dv.y * dv.y;
    }
    m_partial[pair_blocks + block] = stress;
  }
  }  // omp parallel
  if (diverged) {
    for (std::size_t p = 0; p < pairs; ++p) {
      const std::uint32_t i = m_original[m_pair_i[p]], j = m_original[m_pair_j[p]];
      if (!std::isfinite(m_pair_fn[p]) || !std::isfinite(m_pair_ft[p]))
        throw Divergence(m_step, "non-finite force between grains " + std::to_string(i) + " and " +
                                     std::to_string(j));
      if (m_pair_h[p] > 0.5 * std::min(m_radius[m_pair_i[p]], m_radius[m_pair_j[p]]))
        throw Divergence(m_step, "overlap " + show(m_pair_h[p]) + " between grains " +
                                     std::to_string(i) + " and " + std::to_string(j) +
                                     " exceeds half the smaller radius (time step too large?)");
    }
  }
  double contact[4] = {0, 0, 0, 0}, total[4] = {0, 0, 0, 0};
  for (std::size_t b = 0; b < m_partial.size(); ++b)
    for (int c = 0; c < 4; ++c) {
      total[c] += m_partial[b][c];
      if (b < pair_blocks) contact[c] += m_partial[b][c];
    }
  for (int c = 0; c < 4; ++c) {
    m_stress[c] = total[c] / m_box.area();
    m_contact_stress[c] = contact[c] / m_box.area();
  }
}

// --- integration -----------------------------------------------------------------------------

bool Simulation::kick_and_drift() {
  const double dt = m_scales.dt, half_dt = 0.5 * dt, rate = m_scales.shear_rate;
  const double old_height = m_box.height();
  // Pressure control (SPEC §3): the cell expands when over-pressured.
  double new_height = old_height;
  if (m_pressure_control && std::isfinite(m_parameters.pressure_damping)) {
    m_height_rate = (m_stress[3] - 1.0) * m_box.length() / m_parameters.pressure_damping;
    new_height = old_height + dt * m_height_rate;
    if (!(new_height > 0)) throw Divergence(m_step, "cell height became " + show(new_height));
  } else {
    m_height_rate = 0.0;
  }
  const double scale = new_height / old_height;
  m_box.set_height(new_height);
  m_box.set_offset(m_box.offset() + rate * new_height * dt);
  const Box& box = m_box;
  const std::size_t n = size();
  double max_move2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_move2)
  for (std::size_t k = 0; k < n; ++k) {
    Vec2& v = m_velocity[k];
    v += (half_dt * m_inverse_mass[k]) * m_force[k];
    m_omega[k] += half_dt * m_inverse_inertia[k] * m_torque[k];
    Vec2& r = m_position[k];
    // Grains follow the cell affinely in y, and the mean shear flow with them.
    const double y_old = r.y;
    r.y *= scale;
    v.x += rate * ((r.y - 0.5 * new_height) - (y_old - 0.5 * old_height));
    r += dt * v;
    const Crossings c = box.wrap(r);
    v.x -= c.y * rate * new_height;  // Lees–Edwards velocity jump
    int row;
    max_move2 = std::max(max_move2, norm2(box.minimum_image_in_cell(r - m_reference[k], row)));
  }
  m_shear_drift += std::abs(rate * new_height * dt);
  m_lattice_drift += std::abs(new_height - old_height);
  // A pair's separation changes by at most both displacements plus, across the boundary, the
  // change of the image lattice b = (δ, H); δ is allowed the extra shear margin.
  const double moved = 2.0 * std::sqrt(max_move2) + m_lattice_drift;
  return moved >= m_parameters.skin || moved + m_shear_drift >= m_parameters.skin + m_shear_margin;
}

void Simulation::step() {
  if (kick_and_drift()) rebuild_pairs();
  compute_forces(true);
  ++m_step;
  m_time += m_scales.dt;
  m_strain += m_scales.shear_rate * m_scales.dt;
}

// --- output ----------------------------------------------------------------------------------

Frame Simulation::frame() const {
  Frame f;
  f.step = m_step;
  f.time = m_time;
  f.strain = m_strain;
  f.box = m_box;
  f.position = original_order(m_position);
  f.velocity = original_order(m_velocity);
  f.angular_velocity = original_order(m_omega);
  f.radius = original_order(m_radius);
  f.mass = original_order(m_mass);
  f.id = original_order(m_id);
  // Contacts in original indices, i < j, sorted. Swapping i and j flips n and t together, so
  // f_n and the tangential component keep their values.
  struct Row { std::uint32_t i, j; std::size_t p; };
  std::vector<Row> rows;
  for (std::size_t p = 0; p < m_pair_i.size(); ++p)
    if (m_pair_h[p] > 0) {
      const std::uint32_t a = m_original[m_pair_i[p]], b = m_original[m_pair_j[p]];
      rows.push_back({std::min(a, b), std::max(a, b), p});
    }
  std::sort(rows.begin(), rows.end(), [](const Row& u, const Row& v) { return u.i != v.i ? u.i < v.i : u.j < v.j; });
  f.contacts.reserve(rows.size());
  for (const Row& r : rows) f.contacts.push_back(r.i, r.j, m_pair_fn[r.p], m_pair_ft[r.p], m_pair_h[r.p]);
  return f;
}

Observables Simulation::observe() const {
  Observables o;
  o.step = m_step;
  o.time = m_time;
  o.strain = m_strain;
  // Kinetic part recomputed in this order; the contact part is the last force evaluation's.
  const double rate = m_scales.shear_rate, half_height = 0.5 * m_box.height();
  double kinetic[4] = {0, 0, 0, 0}, grain_area = 0.0, energy = 0.0;
  for (std::size_t k = 0; k < size(); ++k) {
    const Vec2 dv{m_velocity[k].x - rate * (m_position[k].y - half_height), m_velocity[k].y};
    const double m = m_mass[k];
    kinetic[0] += m * dv.x * dv.x; kinetic[1] += m * dv.x * dv.y;
    kinetic[2] += m * dv.y * dv.x; kinetic[3] += m * dv.y * dv.y;
    energy += 0.5 * m * norm2(dv);
    grain_area += pi * m_radius[k] * m_radius[k];
  }
  std::size_t contacts = 0;
  for (std::size_t p = 0; p < m_pair_i.size(); ++p)
    if (m_pair_h[p] > 0) ++contacts;
  for (int c = 0; c < 4; ++c) o.stress[c] = m_contact_stress[c] + kinetic[c] / m_box.area();
  o.pressure = o.stress[3];
  o.solid_fraction = grain_area / m_box.area();
  o.height = m_box.height();
  o.coordination = 2.0 * static_cast<double>(contacts) / static_cast<double>(size());
  o.kinetic_energy = energy;
  return o;
}

// --- checkpoints -----------------------------------------------------------------------------

namespace {

constexpr char checkpoint_magic[8] = {'G', 'S', 'C', 'K', 'P', 'T', '0', '1'};

class Binary {
 public:
  explicit Binary(std::fstream& file, const std::string& path) : m_file(file), m_path(path) {}
  template <class T>
  void put(const T& v) { m_file.write(reinterpret_cast<const char*>(&v), sizeof v); }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    m_file.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    m_file.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  template <class T>
  void get(T& v) {
    m_file.read(reinterpret_cast<char*>(&v), sizeof v);
    if (!m_file) throw InputError(m_path + ": truncated checkpoint");
  }
  template <class T>
  void get(std::vector<T>& v) {
    std::uint64_t n = 0;
    get(n);
    if (n > (std::uint64_t(1) << 34)) throw InputError(m_path + ": corrupt checkpoint");
    v.resize(n);
    m_file.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    if (!m_file) throw InputError(m_path + ": truncated checkpoint");
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    get(n);
    if (n > (1u << 20)) throw InputError(m_path + ": corrupt checkpoint");
    s.resize(n);
    m_file.read(s.data(), static_cast<std::streamsize>(n));
    if (!m_file) throw InputError(m_path + ": truncated checkpoint");
  }

 private:
  std::fstream& m_file;
  const std::string& m_path;
};

}  // namespace

void Simulation::save_checkpoint(const std::string& path, const std::vector<std::int64_t>& extra) const {
  const std::string temp = path + ".tmp";
  {
    std::fstream file(temp, std::ios::out | std::ios::binary | std::ios::trunc);
    if (!file) throw InputError("cannot write checkpoint " + temp);
    Binary out(file, temp);
    file.write(checkpoint_magic, 8);
    const Parameters p = m_parameters.to_parameters();
    out.put(static_cast<std::uint64_t>(p.size()));
    for (const auto& [k, v] : p) { out.put(k); out.put(v); }
    out.put(m_pressure_control);
    out.put(m_step); out.put(m_time); out.put(m_strain); out.put(m_height_rate);
    out.put(m_box.length()); out.put(m_box.height()); out.put(m_box.offset());
    out.put(m_position); out.put(m_velocity); out.put(m_force);
    out.put(m_omega); out.put(m_torque); out.put(m_radius); out.put(m_mass); out.put(m_id);
    out.put(m_original);
    out.put(m_pair_i); out.put(m_pair_j); out.put(m_pair_xi); out.put(m_pair_h);
    out.put(m_reference); out.put(m_lattice_drift); out.put(m_shear_drift); out.put(m_shear_margin);
    out.put(std::vector<double>(m_stress, m_stress + 4));
    out.put(std::vector<double>(m_contact_stress, m_contact_stress + 4));
    out.put(extra);
    file.flush();
    if (!file) throw InputError("cannot write checkpoint " + temp);
  }
  std::filesystem::rename(temp, path);
}

Simulation Simulation::load_checkpoint(const std::string& path, std::vector<std::int64_t>& extra) {
  std::fstream file(path, std::ios::in | std::ios::binary);
  if (!file) throw InputError("cannot open checkpoint " + path);
  char magic[8];
  file.read(magic, 8);
  if (!file || std::memcmp(magic, checkpoint_magic, 8) != 0)
    throw InputError(path + ": not a gs-sim checkpoint");
  Binary in(file, path);
  Simulation s;
  std::uint64_t count = 0;
  in.get(count);
  Parameters p;
  for (std::uint64_t k = 0; k < count && k < 1000; ++k) {
    std::string key, value;
    in.get(key);
    in.get(value);
    p[key] = value;
  }
  s.m_parameters = SimParameters::from_parameters(p);
  in.get(s.m_pressure_control);
  in.get(s.m_step); in.get(s.m_time); in.get(s.m_strain); in.get(s.m_height_rate);
  double length, height, offset;
  in.get(length); in.get(height); in.get(offset);
  s.m_box = Box(length, height, offset);
  in.get(s.m_position); in.get(s.m_velocity); in.get(s.m_force);
  in.get(s.m_omega); in.get(s.m_torque); in.get(s.m_radius); in.get(s.m_mass); in.get(s.m_id);
  in.get(s.m_original);
  std::vector<std::uint32_t> pair_i, pair_j;
  std::vector<double> pair_xi, pair_h;
  in.get(pair_i); in.get(pair_j); in.get(pair_xi); in.get(pair_h);
  std::vector<Vec2> reference;
  double drift, shear_drift, shear_margin;
  in.get(reference); in.get(drift); in.get(shear_drift); in.get(shear_margin);
  std::vector<double> stress, contact_stress;
  in.get(stress);
  in.get(contact_stress);
  in.get(extra);
  auto forces = s.m_force;
  auto torques = s.m_torque;
  s.initialise_derived();
  s.m_shear_margin = shear_margin;  // fixed at the start of the run, not by the current H
  s.m_force = std::move(forces);
  s.m_torque = std::move(torques);
  // Rebuild the derived pair data from the saved list, then restore the list bookkeeping so
  // that the next rebuild happens at the same step as in the uninterrupted run.
  s.m_pair_i = pair_i;
  s.m_pair_j = pair_j;
  s.m_pair_xi = pair_xi;
  s.m_pair_h = pair_h;
  s.finish_pairs();
  s.m_reference = std::move(reference);
  s.m_lattice_drift = drift;
  s.m_shear_drift = shear_drift;
  if (stress.size() != 4 || contact_stress.size() != 4) throw InputError(path + ": corrupt checkpoint");
  std::copy(stress.begin(), stress.end(), s.m_stress);
  std::copy(contact_stress.begin(), contact_stress.end(), s.m_contact_stress);
  return s;
}

}  // namespace gs::sim
