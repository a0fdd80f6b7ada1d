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
#include <limits>
#include <numbers>
#include <random>
#include <climits>
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <atomic>
#include <exception>

#include "error.hpp"
#include "shares.hpp"

namespace gs::sim {

namespace {

constexpr double pi = std::numbers::pi;
// What one thread writes on every step must not share a cache line with what another thread
// writes or reads: on this kind of machine a line moving between the cores costs more than a
// pair's force. The blocks' spare sums (Sum, 24 bytes) lie four apart, so that no two blocks
// share a line (nor the first spare the last grain's sum).
constexpr std::size_t spare_stride = 4;

}  // namespace

Simulation::Simulation(const SimParameters& parameters) : m_parameters(parameters) {
  m_parameters.validate();
  random_start();
  initialise_derived();
  rebuild_pairs();
  compute_forces();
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
  compute_forces();
}

void Simulation::initialise_derived() {
  const std::size_t n = m_position.size();
  m_inertia.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double inertia = 0.5 * m_mass[k] * m_radius[k] * m_radius[k];  // disk
    m_inertia[k] = {1.0 / m_mass[k], 1.0 / inertia, m_mass[k]};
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
  const double tangential = m_parameters.stiffness * m_parameters.stiffness_ratio;
  m_law = {m_parameters.stiffness, tangential, m_parameters.friction,
           m_parameters.friction / tangential,
           m_parameters.coulomb_limit == "total" ? 1.0 : 0.0,
           m_parameters.dashpot_pull ? -INFINITY : 0.0};
  const double max_radius = *std::max_element(m_radius.begin(), m_radius.end());
  const double reach = 2.0 * max_radius + m_parameters.skin;
  m_reach = reach;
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
  permute(m_inertia);
  permute(m_id);
  permute(m_original);
  // During a run the views hold each grain's predicted end-of-step velocity, made by the pass
  // that last kicked it from forces that m_force no longer holds (it is kept only at the end
  // of an advance): it moves with its grain. At the start there are no views yet.
  std::vector<GrainView> old;
  if (m_view.size() == order.size()) old.swap(m_view);
  m_view.resize(m_position.size());
  for (std::size_t k = 0; k < m_view.size(); ++k) {
    refresh_view(k);
    if (!old.empty()) m_view[k].velocity_end = old[order[k]].velocity_end;
  }
}

void Simulation::refresh_view(std::size_t k) {
  m_view[k] = {m_position[k], m_velocity[k],
               m_velocity[k] + (0.5 * m_scales.dt * m_inertia[k].inverse_mass) * m_force[k],
               m_omega[k], m_radius[k]};
}

void Simulation::sync_from_views() {
  for (std::size_t k = 0; k < m_view.size(); ++k) {
    m_position[k] = m_view[k].position;
    m_velocity[k] = m_view[k].velocity;
    m_omega[k] = m_view[k].omega;
  }
}

void Simulation::rebuild_pairs() {
  rebuild_begin();
  rebuild_search(0, m_rebuild.chunks);
  rebuild_end();
}

namespace {
/// Grains per chunk of the candidate search (the unit of its parallel work).
constexpr std::size_t search_chunk = 256;
}  // namespace

void Simulation::rebuild_begin() {
  Rebuild& w = m_rebuild;
  const std::size_t n = size();
  const double reach = m_reach;  // the radii do not change
  const double length = m_box.length(), height = m_box.height();
  if (!(3.0 * reach <= length) || !(3.0 * reach <= height))
    throw Divergence(m_step, "the cell (" + show(length) + " x " + show(height) +
                                 ") became smaller than 3 interaction ranges");
  // Springs and previous overlaps of the old list, keyed by the grains' original indices so
  // that they survive the reordering below.
  w.history.clear();
  for (const Pair& q : m_pairs)
    if (q.xi != 0.0 || q.h > 0.0) w.history.push_back({pair_key(q.i, q.j), q.xi, q.h});
  std::sort(w.history.begin(), w.history.end(),
            [](const Rebuild::History& u, const Rebuild::History& v) { return u.key < v.key; });

  w.nx = static_cast<int>(length / reach);
  w.ny = static_cast<int>(height / reach);
  const int nx = w.nx, ny = w.ny;
  w.wx = length / nx;
  const double wy = height / ny;
  w.cell_start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
  w.cell_of.resize(n);
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int cx = std::min(nx - 1, static_cast<int>(m_position[k].x / w.wx));
    const int cy = std::min(ny - 1, static_cast<int>(m_position[k].y / wy));
    w.cell_of[k] = static_cast<std::uint32_t>(cy * nx + cx);
    ++w.cell_start[w.cell_of[k] + 1];
  }
  for (std::size_t c = 1; c < w.cell_start.size(); ++c) w.cell_start[c] += w.cell_start[c - 1];
  {
    std::vector<std::uint32_t> fill(w.cell_start.begin(), w.cell_start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order[fill[w.cell_of[k]]++] = static_cast<std::uint32_t>(k);
  }
  // Grains of a cell become contiguous in memory (the cache locality the pair loop needs).
  sort_spatially(order);
  for (std::size_t c = 0; c + 1 < w.cell_start.size(); ++c)
    for (std::uint32_t k = w.cell_start[c]; k < w.cell_start[c + 1]; ++k) w.cell_of[k] = static_cast<std::uint32_t>(c);
  w.chunks = (n + search_chunk - 1) / search_chunk;
  w.found.resize(w.chunks);
}

std::uint64_t Simulation::pair_key(std::uint32_t a, std::uint32_t b) const {
  const std::uint64_t x = m_original[a], y = m_original[b];
  return x < y ? (x << 32) | y : (y << 32) | x;
}

void Simulation::rebuild_search(std::size_t first_chunk, std::size_t last_chunk) {
  const Rebuild& w = m_rebuild;
  const std::size_t n = size();
  const int nx = w.nx, ny = w.ny;
  const double reach = m_reach, wx = w.wx;
  const auto& cell_start = w.cell_start;
  const auto& cell_of = w.cell_of;
  // Candidates j > i from the three rows around i; across the top (bottom) boundary the row of
  // images is shifted by +δ (−δ), so the x range of cells to visit moves with it.
  const std::size_t chunk = search_chunk;
  for (std::size_t c0 = first_chunk; c0 < last_chunk; ++c0) {
    std::vector<Pair>& found = m_rebuild.found[c0];
    found.clear();
    struct Candidate { std::uint32_t j; double dist2; };
    std::vector<Candidate> mine;
    for (std::size_t i = c0 * chunk; i < std::min(n, (c0 + 1) * chunk); ++i) {
      const Vec2 ri = m_position[i];
      const int cy = static_cast<int>(cell_of[i]) / nx;
      mine.clear();
      for (int dy = -1; dy <= 1; ++dy) {
        int row = cy + dy;
        double shift = 0.0;
        if (row == ny) { row = 0; shift = m_box.offset(); }
        if (row == -1) { row = ny - 1; shift = -m_box.offset(); }
        // Image x = x_j + shift must lie within reach of x_i.
        const int first = static_cast<int>(std::floor((ri.x - shift - reach) / wx));
        const int last = static_cast<int>(std::floor((ri.x - shift + reach) / wx));
        for (int c = first; c <= last && c < first + nx; ++c) {
          const int cx = ((c % nx) + nx) % nx;
          const std::size_t bin = static_cast<std::size_t>(row * nx + cx);
          for (std::uint32_t j = cell_start[bin]; j < cell_start[bin + 1]; ++j) {
            if (j <= i) continue;
            const double cutoff = m_radius[i] + m_radius[j] + m_parameters.skin;
            int image_row;
            const Vec2 d = m_box.minimum_image_in_cell(m_position[j] - ri, image_row);
            const double dist2 = norm2(d);
            if (dist2 < cutoff * cutoff) mine.push_back({j, dist2});
          }
        }
      }
      // A cell can be visited twice in a narrow cell; its grains then appear twice.
      std::sort(mine.begin(), mine.end(), [](const Candidate& u, const Candidate& v) { return u.j < v.j; });
      mine.erase(std::unique(mine.begin(), mine.end(),
                             [](const Candidate& u, const Candidate& v) { return u.j == v.j; }),
                 mine.end());
      for (const Candidate& c : mine) {
        // The spring and overlap of the pair, if it was listed before.
        Pair q;
        q.i = static_cast<std::uint32_t>(i);
        q.j = c.j;
        const double gap = std::sqrt(c.dist2) - (m_radius[i] + m_radius[c.j]);
        q.gap = static_cast<float>(gap);
        if (q.gap > gap) q.gap = std::nextafter(q.gap, -1.0f);  // rounded down
        const std::uint64_t k = pair_key(q.i, q.j);
        const auto it = std::lower_bound(w.history.begin(), w.history.end(), k,
                                         [](const Rebuild::History& u, std::uint64_t v) { return u.key < v; });
        if (it != w.history.end() && it->key == k) {
          q.xi = it->xi;
          q.h = it->h;
          if (q.h > 0) q.gap = -1.0f;  // touched at the last step: always evaluated
        }
        found.push_back(q);
      }
    }
  }
}

void Simulation::rebuild_end() {
  std::size_t total = 0;
  for (const auto& c : m_rebuild.found) total += c.size();
  m_pairs.clear();
  m_pairs.reserve(total);
  for (const auto& c : m_rebuild.found) m_pairs.insert(m_pairs.end(), c.begin(), c.end());
  finish_pairs();
}

void Simulation::finish_pairs() {
  const std::size_t n = size();
  const std::size_t pairs = m_pairs.size();
  // Blocks of pairs by the grain block of i; within a block in list order (by i, then j: the
  // grains a block's pass reads stay close in memory).
  m_block_pair.assign(blocks() + 1, 0);
  for (std::size_t p = 0; p < pairs; ++p) {
    const Pair& q = m_pairs[p];
    if (!(q.i < q.j) || q.j >= n || (p > 0 && q.i / grain_block < m_pairs[p - 1].i / grain_block))
      throw std::logic_error("the neighbour list is not grouped by the block of i with i < j");
    ++m_block_pair[q.i / grain_block + 1];
  }
  for (std::size_t b = 1; b < m_block_pair.size(); ++b) m_block_pair[b] += m_block_pair[b - 1];
  // The clock starts again; a pair is due for a distance check once the clock reaches its gap.
  m_clock = 0.0;
  m_due.resize(pairs);
  for (std::size_t p = 0; p < pairs; ++p) m_due[p] = m_pairs[p].gap;
  m_pair_constants.resize(pairs);
  const double kn = m_parameters.stiffness;
  for (std::size_t p = 0; p < pairs; ++p) {
    Pair& q = m_pairs[p];
    const double reduced = m_mass[q.i] * m_mass[q.j] / (m_mass[q.i] + m_mass[q.j]);
    const double dij = 4.0 * m_radius[q.i] * m_radius[q.j] / (m_radius[q.i] + m_radius[q.j]);
    m_pair_constants[p] = {2.0 * m_scales.damping_ratio * std::sqrt(reduced * kn),
                           m_scales.surface_energy * std::sqrt(2.0 * dij)};
  }
  // Results are recomputed; the previous overlap is kept (it tells a new contact).
  m_pair_force.assign(pairs, PairForce{});
  // A pair whose j lies in a later grain block than i is added to j after the pair loop,
  // from the per-grain list m_cross_offset / m_cross_slots (in pair order).
  m_cross_offset.assign(n + 1, 0);
  for (const Pair& q : m_pairs)
    if (q.i / grain_block != q.j / grain_block) ++m_cross_offset[q.j + 1];
  for (std::size_t k = 1; k <= n; ++k) m_cross_offset[k] += m_cross_offset[k - 1];
  const std::size_t crossing = m_cross_offset[n];
  m_cross_slots.resize(crossing);
  m_partial.resize(2 * blocks());                // pair and kinetic stress of each block
  m_sum.resize(n + (blocks() + 1) * spare_stride);  // one spare sum per block
  m_cross.assign(crossing + (blocks() + 1) * spare_stride, Sum{});
  m_block_slot.assign(blocks() + 1, 0);
  std::vector<std::uint32_t> fill(m_cross_offset.begin(), m_cross_offset.end() - 1);
  std::uint32_t slot = 0;
  for (std::size_t p = 0; p < pairs; ++p) {
    Pair& q = m_pairs[p];
    if (q.i / grain_block != q.j / grain_block) {
      m_cross_slots[fill[q.j]++] = slot;
      q.slot = slot++;
      ++m_block_slot[q.i / grain_block + 1];
    } else {
      q.slot = static_cast<std::uint32_t>(crossing + (q.i / grain_block + 1) * spare_stride);
    }
  }
  for (std::size_t b = 1; b < m_block_slot.size(); ++b) m_block_slot[b] += m_block_slot[b - 1];
  // Per block, the grains of later blocks its pairs read, and the cross slots its grains
  // receive, both ascending (a thread takes a suffix of the first, a prefix of the second).
  {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> far, inbound;  // (block, grain or slot)
    for (const Pair& q : m_pairs)
      if (q.i / grain_block != q.j / grain_block) {
        far.emplace_back(q.i / grain_block, q.j);
        inbound.emplace_back(q.j / grain_block, q.slot);
      }
    const auto to_csr = [&](std::vector<std::pair<std::uint32_t, std::uint32_t>>& list,
                            std::vector<std::uint32_t>& offset, std::vector<std::uint32_t>& value) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      offset.assign(blocks() + 1, 0);
      value.resize(list.size());
      for (std::size_t e = 0; e < list.size(); ++e) {
        ++offset[list[e].first + 1];
        value[e] = list[e].second;
      }
      for (std::size_t b = 1; b < offset.size(); ++b) offset[b] += offset[b - 1];
    };
    to_csr(far, m_far_offset, m_block_far);
    to_csr(inbound, m_inbound_offset, m_block_inbound);
  }
  m_peculiar.assign(n, Vec2{});
  m_reference_height = m_box.height();
  m_strain_since_rebuild = 0.0;
  m_peculiar_max = 0.0;
  ++m_rebuilds;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::neighbour_pairs() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const Pair& q : m_pairs) {
    const std::uint32_t a = m_original[q.i], b = m_original[q.j];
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
      // Search the images explicitly rather than trusting the minimum image.
      double best = 1e300;
      for (int u = -2; u <= 2; ++u)
        for (int v = -2; v <= 2; ++v)
          best = std::min(best, norm2(position[j] - position[i] + double(u) * a + double(v) * b));
      const double cutoff = radius[i] + radius[j] + m_parameters.skin;
      if (best < cutoff * cutoff) out.emplace_back(i, j);
    }
  return out;
}

// --- forces ----------------------------------------------------------------------------------

std::size_t Simulation::blocks() const { return (size() + grain_block - 1) / grain_block; }

// On two threads at N = 1000 a thread's share of a step took 1.5 times what half of a
// single-thread step takes: the lines another core wrote (the views of the grains across a
// share boundary, the forces left in cross slots) arrived one miss at a time, each costing
// a transfer between the cores. Asked for all at once, at the start of the phase, their
// transfers overlap each other and the work on the share's own grains.
namespace {
/// Loads one byte of a line and discards it. A real load, not a prefetch hint: a burst of
/// prefetches for lines another core holds was dropped here (no gain), loads are not.
inline void touch(const void* line) {
  const unsigned char byte = *static_cast<const volatile unsigned char*>(line);
  asm volatile("" : : "r"(byte));
}
}  // namespace

void Simulation::fetch_far_views(std::size_t begin, std::size_t end) const {
  const std::uint32_t limit = static_cast<std::uint32_t>(end * grain_block);
  for (std::size_t b = begin; b < end; ++b)
    for (std::uint32_t e = m_far_offset[b + 1]; e > m_far_offset[b] && m_block_far[e - 1] >= limit; --e)
      touch(&m_view[m_block_far[e - 1]]);
}

void Simulation::fetch_inbound(std::size_t begin, std::size_t end) const {
  const std::uint32_t limit = m_block_slot[begin];
  for (std::size_t b = begin; b < end; ++b)
    for (std::uint32_t e = m_inbound_offset[b]; e < m_inbound_offset[b + 1] && m_block_inbound[e] < limit; ++e)
      touch(&m_cross[m_block_inbound[e]]);
}

void Simulation::pair_forces(std::size_t block_begin, std::size_t block_end, bool& diverged,
                             bool record) {
  const double shear_velocity = m_scales.shear_rate * m_box.height();  // of the image above
  const double dilation_rate = m_height_rate / m_box.height();
  const double dt = m_scales.dt;
  const std::size_t n = size();
  const Box box = m_box;  // a copy: in registers, not reloaded after every store
  const ContactLaw law = m_law;
  const GrainView* view = m_view.data();
  Pair* pair = m_pairs.data();
  // Contact forces for the output, only where a frame may follow: the other steps write them
  // to one line of their own instead of streaming through the whole array.
  PairForce* out = m_pair_force.data();
  PairForce sink;
  Sum* sum = m_sum.data();
  Sum* cross = m_cross.data();
  const PairConstants* constants = m_pair_constants.data();
  double* due = m_due.data();
  const double clock = m_clock;
  const double reach_bound2 = m_reach * m_reach, inverse_two_reach = 0.5 / m_reach;
  fetch_far_views(block_begin, block_end);
  for (std::size_t block = block_begin; block < block_end; ++block) {
    const std::size_t first = block * grain_block, last = std::min(n, first + grain_block);
    const std::size_t spare = n + (block + 1) * spare_stride;  // receives what belongs to a later block
    for (std::size_t k = first; k < last; ++k) sum[k] = {};
    // Pass 0: the pairs due for a distance check (commit_drift), compacted without branches.
    const std::size_t begin = m_block_pair[block], end = m_block_pair[block + 1];
    static thread_local std::vector<std::uint32_t> check;
    if (check.size() < end - begin) check.resize(end - begin);
    std::size_t checks = 0;
    for (std::size_t p = begin; p < end; ++p) {
      check[checks] = static_cast<std::uint32_t>(p);
      checks += due[p] <= clock;
    }
    // Pass 1, without branches: which of them touch now or touched at the last step (those
    // are always due). About half do, at random, so a branch here would mispredict often.
    // A pair found apart is due again once the clock has advanced by a lower bound of its
    // gap: g = |r| − ρ ≥ (min(|r|², R²) − ρ²) / 2R for ρ ≤ R (no square root).
    struct Active { std::uint32_t p; int row; double dx, dy; };  // no initialisers
    struct Metric { double dist2, reach; };  // apart, for the vectorised roots
    struct Roots { double dist, inverse, root_h; };
    static thread_local std::vector<Active> active;
    static thread_local std::vector<Metric> metric;
    static thread_local std::vector<Roots> roots;
    if (active.size() < checks) {
      active.resize(checks);
      metric.resize(checks);
      roots.resize(checks);
    }
    std::size_t count = 0;
    for (std::size_t e = 0; e < checks; ++e) {
      const std::uint32_t p = check[e];
      Pair& q = pair[p];
      const GrainView& a = view[q.i];
      const GrainView& b = view[q.j];
      int row;
      const Vec2 dr = box.minimum_image_in_cell(b.position - a.position, row);
      const double reach = a.radius + b.radius;
      const double dist2 = norm2(dr);
      active[count] = {p, row, dr.x, dr.y};
      metric[count] = {dist2, reach};
      count += (dist2 < reach * reach) | (q.h > 0);
      due[p] = clock + (std::min(dist2, reach_bound2) - reach * reach) * inverse_two_reach;
    }
    // The square roots and the division of the contact law, for all of them at once: in
    // vector registers they cost a quarter of what one pair at a time does, and the results
    // are the same (both are correctly rounded).
    {
      const Metric* __restrict in = metric.data();
      Roots* __restrict to = roots.data();
#pragma omp simd
      for (std::size_t e = 0; e < count; ++e) {
        const double dist = std::sqrt(in[e].dist2);
        to[e] = {dist, 1.0 / dist, std::sqrt(std::max(in[e].reach - dist, 0.0))};
      }
    }
    // The block's cross slots hold last step's forces: a pair no longer touching adds 0.
    std::fill(cross + m_block_slot[block], cross + m_block_slot[block + 1], Sum{});
    // Pass 2: the contact law on those pairs, in pair order, each force added at once to i and,
    // within the block, to j. Stress summed in registers and stored once per block.
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (std::size_t e = 0; e < count; ++e) {
      const Active& c = active[e];
      Pair& q = pair[c.p];
      const GrainView& a = view[q.i];
      const GrainView& b = view[q.j];
      const Vec2 dr{c.dx, c.dy};
      const double reach = a.radius + b.radius;
      // Relative velocity of j's image: the image row moves with −row (γ̇H, 0), and the affine
      // dilation of the cell adds (0, Ḣ/H dr_y).
      const Vec2 frame_velocity{-c.row * shear_velocity, dilation_rate * dr.y};
      const double dist = roots[e].dist;
      const Vec2 n_ij = roots[e].inverse * dr;
      // The stored velocities are at t + dt/2. The slip over the step uses them (midpoint
      // rule); the dashpot needs dh/dt at t + dt, predicted with the last forces, or its lag of
      // dt/2 would cost a first-order error in the restitution.
      const double dh_dt = -dot(b.velocity_end - a.velocity_end + frame_velocity, n_ij);
      Vec2 force;
      double ft = 0.0;
      if (!(metric[e].dist2 < reach * reach)) {
        // Opened during the last step: the spring is forgotten, and the pair gets the dashpot
        // impulse of the part of this window the contact still filled
        // (ContactLaw::dashpot_weight). Not a contact for the output.
        q.xi = q.h = 0.0;
        force = (ContactLaw::opened_weight(dist - reach, dh_dt, dt) * constants[c.p].damping * dh_dt) * n_ij;
      } else {
        const Vec2 t = perp(n_ij);
        const double h = reach - dist;
        const double slip = dot(b.velocity - a.velocity + frame_velocity, t) -
                            (a.omega * a.radius + b.omega * b.radius);
        const auto f = law.evaluate(constants[c.p], h, roots[e].root_h, dh_dt, slip * dt, dt, q.h > 0, q.xi);
        force = f.normal_force * n_ij + f.tangential_force * t;
        ft = f.tangential_force;
        (record ? out[c.p] : sink) = {f.normal_force, ft};
        q.h = h;
        if (!std::isfinite(f.normal_force) || !std::isfinite(f.tangential_force) ||
            h > 0.5 * std::min(a.radius, b.radius)) {
          diverged = true;
          out[c.p] = {f.normal_force, ft};  // for check_divergence to name the pair
        }
      }
      cross[q.slot] = {force, ft};  // the spare slot if j is in this block
      Sum& to_i = sum[q.i];
      to_i.force -= force;
      to_i.ft += ft;
      Sum& to_j = sum[q.j < last ? q.j : spare];  // a select, not a branch
      to_j.force += force;
      to_j.ft += ft;
      s0 += force.x * dr.x; s1 += force.x * dr.y;
      s2 += force.y * dr.x; s3 += force.y * dr.y;
    }
    m_partial[block].sum = {s0, s1, s2, s3};
  }
}

void Simulation::check_divergence() const {
  for (std::size_t p = 0; p < m_pairs.size(); ++p) {
    const Pair& q = m_pairs[p];
    const std::uint32_t i = m_original[q.i], j = m_original[q.j];
    if (!std::isfinite(m_pair_force[p].fn) || !std::isfinite(m_pair_force[p].ft))
      throw Divergence(m_step, "non-finite force between grains " + std::to_string(i) + " and " +
                                   std::to_string(j));
    if (q.h > 0.5 * std::min(m_radius[q.i], m_radius[q.j]))
      throw Divergence(m_step, "overlap " + show(q.h) + " between grains " +
                                   std::to_string(i) + " and " + std::to_string(j) +
                                   " exceeds half the smaller radius (time step too large?)");
  }
}

double Simulation::contact_sum(int c) const {
  double sum = 0.0;
  for (std::size_t b = 0; b < blocks(); ++b) sum += m_partial[b].sum[c];
  return sum;
}

void Simulation::sum_stress(double* total, double* contact, double area) const {
  // Block order: the same sums on any number of threads. The kinetic sums follow the pair
  // sums in m_partial, so the total continues the contact part's sum.
  const std::size_t blocks = this->blocks();
  for (int c = 0; c < 4; ++c) {
    contact[c] = total[c] = contact_sum(c);
    for (std::size_t b = blocks; b < m_partial.size(); ++b) total[c] += m_partial[b].sum[c];
    total[c] /= area;
    contact[c] /= area;
  }
}

void Simulation::compute_forces() {
  bool diverged = false;
  pair_forces(0, blocks(), diverged, true);
  grain_pass<Pass::totals>(0, blocks(), m_box, true);
  if (diverged) check_divergence();
  sum_stress(m_stress, m_contact_stress, m_box.area());
  m_kinetic_before = m_stress[3] - m_contact_stress[3];  // no step before: the same one
}

// --- integration -----------------------------------------------------------------------------

Box Simulation::next_box(double stress_yy, std::int64_t step, double& height_rate) const {
  const double dt = m_scales.dt;
  Box box = m_box;
  // Pressure control (docs/model.md): the cell expands when over-pressured.
  double new_height = box.height();
  height_rate = 0.0;
  if (m_pressure_control && std::isfinite(m_parameters.pressure_damping)) {
    height_rate = (stress_yy - 1.0) * box.length() / m_parameters.pressure_damping;
    new_height = box.height() + dt * height_rate;
    if (!(new_height > 0)) throw Divergence(step, "cell height became " + show(new_height));
  }
  box.set_height(new_height);
  box.set_offset(box.offset() + m_scales.shear_rate * new_height * dt);
  return box;
}

bool Simulation::commit_drift(const Box& box, double height_rate, const Moves& moves) {
  // The clock of the pair checks (pair_forces): a bound on how much closer any two grains
  // within R = d_max + skin of each other came in this step. Their separation r changed by
  // the difference of their displacements apart from the mean flow (each at most u), and by
  // the mean flow acting on r: the shear γ̇ dt s r_y and the dilation (s − 1) r_y, with
  // s = H'/H. So |Δr| ≤ 2u + (|γ̇| dt s + |s − 1|) R, and a pair apart by more than the
  // clock's advance since its last check is still apart (a pair farther than R must first
  // come within R). Images across the Lees–Edwards boundary follow the same law.
  const double s = box.height() / m_box.height();
  m_clock += 2.0 * std::sqrt(moves.step2) +
             (std::abs(m_scales.shear_rate) * m_scales.dt * s + std::abs(s - 1.0)) * m_reach;
  // Should a velocity ever be non-finite, every pair is checked (and the pair loop reports).
  if (std::isnan(m_clock)) m_clock = std::numeric_limits<double>::infinity();
  m_box = box;
  m_height_rate = height_rate;
  m_strain_since_rebuild += std::abs(m_scales.shear_rate * m_scales.dt);
  // Over the steps since the rebuild, the separation of two grains changes by the difference
  // of their displacements apart from the mean flow (each at most U now, at most U_max since
  // the rebuild) and by the mean flow itself, the shear γ and the dilation s = H/H_ref − 1
  // acting on the separation. A pair that was not listed (|r| ≥ r_i + r_j + skin) is still
  // apart while
  //   skin ≥ 2U + 2 U_max γ + (γ (1 + s) + s) (d_max + skin).
  // Across the Lees–Edwards boundary the same holds: the image row moves with the mean flow.
  // Measured in the laboratory frame instead, the mean flow γ̇H/2 at the top and bottom of a
  // tall cell forced a rebuild every few tens of steps.
  const double gamma = m_strain_since_rebuild;
  const double dilation = std::abs(box.height() / m_reference_height - 1.0);
  const double affine = gamma * (1.0 + dilation) + dilation;
  // U enters twice: as the displacements' difference now, and through the shear of the
  // separation, which saw the largest U since the rebuild.
  const double peculiar = std::sqrt(moves.since_rebuild2);
  m_peculiar_max = std::max(m_peculiar_max, peculiar);
  const double moved = 2.0 * peculiar + 2.0 * m_peculiar_max * gamma;
  const double skin = m_parameters.skin;
  return moved + affine * m_reach >= skin || !(affine < 0.5);
}

void Simulation::finish_step() {
  ++m_step;
  m_time += m_scales.dt;
  m_strain += m_scales.shear_rate * m_scales.dt;
}

void Simulation::step() { advance(1); }

namespace {

/// A barrier for the threads of one parallel region: it spins first, then sleeps. On this kind
/// of machine an OpenMP barrier costs about 1.4 µs and a fork and join 3 µs, against 0.5 µs for
/// a spinning counter, and a step at N = 1000 lasts about 20 µs on two threads. A waiter that
/// only spun (or yielded) while its partner waits for a core, as when two multi-threaded runs
/// share the machine, can lose a whole time slice per barrier; after the spin it sleeps on the
/// counter (a Linux futex) until the last thread wakes it.
class StepBarrier {
 public:
  explicit StepBarrier(int threads) : m_threads(threads) {}
  void wait() {
    if (m_threads == 1) return;
    const unsigned generation = m_generation.load(std::memory_order_seq_cst);
    if (m_arrived.fetch_add(1, std::memory_order_seq_cst) == m_threads - 1) {
      m_arrived.store(0, std::memory_order_relaxed);
      m_generation.store(generation + 1, std::memory_order_seq_cst);
      // Sequentially consistent with the sleeper's count-then-check: one of the two sees the
      // other, so no sleeper is left behind.
      if (m_sleepers.load(std::memory_order_seq_cst) > 0)
        syscall(SYS_futex, reinterpret_cast<unsigned*>(&m_generation), FUTEX_WAKE_PRIVATE, INT_MAX,
                nullptr, nullptr, 0);
      return;
    }
    for (unsigned spins = 0; spins < (1u << 12); ++spins) {
      if (m_generation.load(std::memory_order_acquire) != generation) return;
      __builtin_ia32_pause();
    }
    m_sleepers.fetch_add(1, std::memory_order_seq_cst);
    while (m_generation.load(std::memory_order_seq_cst) == generation)
      syscall(SYS_futex, reinterpret_cast<unsigned*>(&m_generation), FUTEX_WAIT_PRIVATE, generation,
              nullptr, nullptr, 0);  // returns at once if the generation has already moved on
    m_sleepers.fetch_sub(1, std::memory_order_relaxed);
  }

 private:
  static_assert(sizeof(std::atomic<unsigned>) == sizeof(unsigned));
  const int m_threads;
  alignas(64) std::atomic<int> m_arrived{0};
  alignas(64) std::atomic<unsigned> m_generation{0};
  alignas(64) std::atomic<int> m_sleepers{0};
};

}  // namespace

void Simulation::advance(std::int64_t steps) {
  if (steps <= 0) return;
  const std::size_t blocks = this->blocks();
  const int threads = static_cast<int>(std::min<std::size_t>(omp_get_max_threads(), blocks));
  StepBarrier barrier(threads);
  std::vector<Moves> largest(static_cast<std::size_t>(threads) * 4);  // a cache line each
  std::vector<char> diverged(static_cast<std::size_t>(threads) * 64, 0);
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  bool rebuild = false;  // written by thread 0 before a barrier, read after it
  const std::int64_t start = m_step;
  // One parallel region for all the steps; every phase works on fixed blocks of grains (the
  // thread's share of them), so the results do not depend on the number of threads. A step
  // is three phases between barriers: the rebuild decision (thread 0), the pair forces, and
  // one pass over the grains that closes the step and opens the next (grain_pass); only the
  // first step of the advance is opened alone (drift) and the last closed alone.
  // The threads' shares of the blocks: contiguous, set every 64 steps from the measured busy
  // times (balance_shares). Pairs are listed with i < j, so the thread of the lower blocks reads
  // the grains of the next (and, through the periodic boundary, of the last) share: on a
  // machine where memory moves slowly between cores its share must be smaller. The shares do
  // not change the results.
  std::vector<std::size_t> bound(static_cast<std::size_t>(threads) + 1);
  for (int u = 0; u <= threads; ++u) bound[u] = m_share.size() == bound.size() ? m_share[u] : blocks * u / threads;
  std::vector<double> busy(static_cast<std::size_t>(threads) * 8, 0.0);
  constexpr std::int64_t balance_every = 64;
  // Busy times only steer the shares of several threads (a clock read costs about 35 ns here).
  const auto now = [threads] { return threads > 1 ? omp_get_wtime() : 0.0; };
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    // The pressure control of a step reads the contact σ_yy of the last step and the kinetic
    // σ_yy of the step before it: grain_pass computes the kinetic part in the same pass as the
    // drift it steers. Both parts come from the block sums, in block order.
    double kinetic_before = m_kinetic_before, kinetic_last = m_stress[3] - m_contact_stress[3];
    double height_rate = 0.0;
    Box box = m_box;
    bool opened = true;
    try {
      box = next_box(m_contact_stress[3] + kinetic_before, start, height_rate);
    } catch (...) {
      // Every thread computes the same box, so all of them stop here.
      if (t == 0) failure = std::current_exception();
      opened = false;
    }
    double clock = now();
    if (opened) {
      const std::size_t first = bound[t] * grain_block, last = std::min(size(), bound[t + 1] * grain_block);
      largest[4 * t] = drift(first, last, box);  // the later steps are opened by grain_pass
    }
    busy[8 * t] += now() - clock;
    for (std::int64_t s = 0; opened && s < steps; ++s) {
      const std::size_t own_begin = bound[t], own_end = bound[t + 1];
      // Every share has drifted: the drift above, or the pass at the end of the last step,
      // whose barrier also serves this step (sum_stress reads the area of its own copy).
      if (s == 0) barrier.wait();
      if (t == 0) {
        Moves moves{0.0, 0.0};
        for (int u = 0; u < threads; ++u) {
          moves.since_rebuild2 = std::max(moves.since_rebuild2, largest[4 * u].since_rebuild2);
          moves.step2 = std::max(moves.step2, largest[4 * u].step2);
        }
        try {
          rebuild = commit_drift(box, height_rate, moves);
          if (rebuild) {
            sync_from_views();
            rebuild_begin();
          }
        } catch (...) {
          failure = std::current_exception();
          failed.store(true, std::memory_order_relaxed);
        }
      }
      barrier.wait();
      if (failed.load(std::memory_order_relaxed)) break;
      if (rebuild) {
        // The candidate search on all threads, the rest of the rebuild on one.
        const std::size_t chunks = m_rebuild.chunks;
        rebuild_search(chunks * t / threads, chunks * (t + 1) / threads);
        barrier.wait();
        if (t == 0) {
          try {
            rebuild_end();
          } catch (...) {  // nothing may leave the parallel region but through `failure`
            failure = std::current_exception();
            failed.store(true, std::memory_order_relaxed);
          }
        }
        barrier.wait();
        if (failed.load(std::memory_order_relaxed)) break;
      }
      bool mine = false;
      clock = now();
      pair_forces(own_begin, own_end, mine, s + 1 == steps);
      diverged[64 * t] = mine;
      busy[8 * t] += now() - clock;
      barrier.wait();
      bool any = false;
      for (int u = 0; u < threads; ++u) any = any || diverged[64 * u];
      if (any) break;  // after the region, check_divergence names the pair
      // The next step's cell, from this step's contact stress (the sum sum_stress takes).
      opened = s + 1 < steps;
      if (opened) {
        try {
          box = next_box(contact_sum(3) / m_box.area() + kinetic_last, start + s + 1, height_rate);
        } catch (...) {
          if (t == 0) failure = std::current_exception();
          opened = false;  // this step is still closed, then all threads stop
        }
      }
      const double area = m_box.area();  // this step's, before thread 0 commits the next
      clock = now();
      if (opened) largest[4 * t] = grain_pass<Pass::close_and_open>(own_begin, own_end, box, false);
      else grain_pass<Pass::close>(own_begin, own_end, m_box, true);
      busy[8 * t] += now() - clock;
      barrier.wait();
      double total[4], contact[4];
      sum_stress(total, contact, area);
      kinetic_before = kinetic_last;
      kinetic_last = total[3] - contact[3];
      if (t == 0) {
        std::copy(total, total + 4, m_stress);
        std::copy(contact, contact + 4, m_contact_stress);
        m_kinetic_before = kinetic_before;
        finish_step();
      }
      if (opened && threads > 1 && (start + s + 1) % balance_every == 0) {
        // Everyone reads the busy times before thread 0 moves the bounds.
        barrier.wait();
        if (t == 0) {
          balance_shares(bound, busy, 8);
          for (int u = 0; u < threads; ++u) busy[8 * u] = 0.0;
        }
        barrier.wait();
      }
    }
  }  // omp parallel
  sync_from_views();
  m_share = bound;
  if (failure) std::rethrow_exception(failure);
  for (int u = 0; u < threads; ++u)
    if (diverged[64 * u]) check_divergence();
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
  for (std::size_t p = 0; p < m_pairs.size(); ++p)
    if (m_pairs[p].h > 0) {
      const std::uint32_t a = m_original[m_pairs[p].i], b = m_original[m_pairs[p].j];
      rows.push_back({std::min(a, b), std::max(a, b), p});
    }
  std::sort(rows.begin(), rows.end(), [](const Row& u, const Row& v) { return u.i != v.i ? u.i < v.i : u.j < v.j; });
  f.contacts.reserve(rows.size());
  for (const Row& r : rows) f.contacts.push_back(r.i, r.j, m_pair_force[r.p].fn, m_pair_force[r.p].ft, m_pairs[r.p].h);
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
  for (const Pair& q : m_pairs)
    if (q.h > 0) ++contacts;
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

// Version 02: the arithmetic of the force loop changed (rounding differs from 01), so a run
// checkpointed by an older gs-sim would not continue bit for bit; such checkpoints are refused.
constexpr char checkpoint_magic[8] = {'G', 'S', 'C', 'K', 'P', 'T', '0', '3'};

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
    std::vector<std::uint32_t> pair_i, pair_j;
    std::vector<double> pair_xi, pair_h;
    for (const Pair& q : m_pairs) {
      pair_i.push_back(q.i);
      pair_j.push_back(q.j);
      pair_xi.push_back(q.xi);
      pair_h.push_back(q.h);
    }
    out.put(pair_i); out.put(pair_j); out.put(pair_xi); out.put(pair_h);
    out.put(m_peculiar); out.put(m_reference_height); out.put(m_strain_since_rebuild);
    out.put(m_peculiar_max);
    out.put(std::vector<double>(m_stress, m_stress + 4));
    out.put(std::vector<double>(m_contact_stress, m_contact_stress + 4));
    out.put(m_kinetic_before);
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
  if (file && std::memcmp(magic, checkpoint_magic, 6) == 0 && std::memcmp(magic, checkpoint_magic, 8) != 0)
    throw InputError(path + ": checkpoint of another gs-sim version (format " +
                     std::string(magic + 6, 2) + ", this one writes " +
                     std::string(checkpoint_magic + 6, 2) + "); it cannot continue bit for bit, "
                     "restart the run or use --init on its last frame");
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
  double reference_height, strain_since, peculiar_max;
  in.get(reference); in.get(reference_height); in.get(strain_since); in.get(peculiar_max);
  std::vector<double> stress, contact_stress;
  in.get(stress);
  in.get(contact_stress);
  in.get(s.m_kinetic_before);
  in.get(extra);
  auto forces = s.m_force;
  auto torques = s.m_torque;
  s.initialise_derived();
  s.m_force = std::move(forces);
  s.m_torque = std::move(torques);
  // Rebuild the derived pair data from the saved list, then restore the list bookkeeping so
  // that the next rebuild happens at the same step as in the uninterrupted run.
  if (pair_j.size() != pair_i.size() || pair_xi.size() != pair_i.size() ||
      pair_h.size() != pair_i.size())
    throw InputError(path + ": corrupt checkpoint");
  s.m_pairs.resize(pair_i.size());
  for (std::size_t e = 0; e < pair_i.size(); ++e) {
    if (pair_i[e] >= pair_j[e] || pair_j[e] >= s.size() ||
        (e > 0 && pair_i[e] / grain_block < pair_i[e - 1] / grain_block))
      throw InputError(path + ": corrupt checkpoint (neighbour list)");
    s.m_pairs[e].i = pair_i[e];
    s.m_pairs[e].j = pair_j[e];
    s.m_pairs[e].xi = pair_xi[e];
    s.m_pairs[e].h = pair_h[e];
  }
  s.finish_pairs();
  s.m_view.resize(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) s.refresh_view(k);
  if (reference.size() != s.size()) throw InputError(path + ": corrupt checkpoint");
  s.m_peculiar = std::move(reference);
  s.m_reference_height = reference_height;
  s.m_strain_since_rebuild = strain_since;
  s.m_peculiar_max = peculiar_max;
  // The pairs' check thresholds are not kept: every pair is due at the first step (which pairs
  // are checked does not change the results, only which ones are skipped as apart).
  std::fill(s.m_due.begin(), s.m_due.end(), -std::numeric_limits<double>::infinity());
  if (stress.size() != 4 || contact_stress.size() != 4) throw InputError(path + ": corrupt checkpoint");
  std::copy(stress.begin(), stress.end(), s.m_stress);
  std::copy(contact_stress.begin(), contact_stress.end(), s.m_contact_stress);
  return s;
}

}  // namespace gs::sim
