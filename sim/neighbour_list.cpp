#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "divergence.hpp"
#include "error.hpp"

namespace gs::sim {

namespace {
/// Grains per chunk of the candidate search (the unit of its parallel work).
constexpr std::size_t search_chunk = 256;
}  // namespace

std::uint64_t NeighbourList::pair_key(const Grains& grains, std::uint32_t a, std::uint32_t b) const {
  const std::uint64_t x = grains.original[a], y = grains.original[b];
  return x < y ? (x << 32) | y : (y << 32) | x;
}

void NeighbourList::begin_rebuild(Grains& grains, const Box& box, std::int64_t step, double dt) {
  Work& w = m_work;
  const std::size_t n = grains.size();
  const double length = box.length(), height = box.height();
  if (!(3.0 * m_reach <= length) || !(3.0 * m_reach <= height))
    throw Divergence(step, "the cell (" + show(length) + " x " + show(height) +
                               ") became smaller than 3 interaction ranges");
  // A grain outside the cell was thrown farther than the wrap could bring back (a velocity
  // that diverged): the cell index below would not exist.
  for (std::size_t k = 0; k < n; ++k)
    if (!box.contains(grains.position[k]))
      throw Divergence(step, "grain " + std::to_string(grains.original[k]) + " left the cell (position " +
                                 show(grains.position[k].x) + ", " + show(grains.position[k].y) + ")");
  // Springs and previous overlaps of the old list, keyed by the grains' original indices so
  // that they survive the reordering below.
  w.history.clear();
  for (const Pair& q : pairs)
    if (q.xi != 0.0 || q.h > 0.0) w.history.push_back({pair_key(grains, q.i, q.j), q.xi, q.h});
  std::sort(w.history.begin(), w.history.end(),
            [](const Work::History& u, const Work::History& v) { return u.key < v.key; });

  // A grid beyond 2^26 cells (half a gigabyte of cell lists) is no cell a run reaches: it grew
  // without bound (a pressure control that diverged) or came from damaged data.
  if (!(length / m_reach * (height / m_reach) <= double(1 << 26)))
    throw Divergence(step, "the cell (" + show(length) + " x " + show(height) +
                               ") grew beyond the neighbour grid's 2^26 cells");
  w.nx = static_cast<int>(length / m_reach);
  w.ny = static_cast<int>(height / m_reach);
  const int nx = w.nx, ny = w.ny;
  w.wx = length / nx;
  const double wy = height / ny;
  w.cell_start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
  w.cell_of.resize(n);
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int cx = std::min(nx - 1, static_cast<int>(grains.position[k].x / w.wx));
    const int cy = std::min(ny - 1, static_cast<int>(grains.position[k].y / wy));
    w.cell_of[k] = static_cast<std::uint32_t>(cy * nx + cx);
    ++w.cell_start[w.cell_of[k] + 1];
  }
  for (std::size_t c = 1; c < w.cell_start.size(); ++c) w.cell_start[c] += w.cell_start[c - 1];
  {
    std::vector<std::uint32_t> fill(w.cell_start.begin(), w.cell_start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order[fill[w.cell_of[k]]++] = static_cast<std::uint32_t>(k);
  }
  // Grains of a cell become contiguous in memory (the cache locality the force pass needs).
  grains.permute(order, dt);
  for (std::size_t c = 0; c + 1 < w.cell_start.size(); ++c)
    for (std::uint32_t k = w.cell_start[c]; k < w.cell_start[c + 1]; ++k) w.cell_of[k] = static_cast<std::uint32_t>(c);
  w.chunks = (n + search_chunk - 1) / search_chunk;
  w.found.resize(w.chunks);
}

void NeighbourList::search(const Grains& grains, const Box& box, std::size_t first_chunk,
                           std::size_t last_chunk) {
  const Work& w = m_work;
  const std::size_t n = grains.size();
  const int nx = w.nx;
  const double reach = m_reach, wx = w.wx;
  const auto& position = grains.position;
  const auto& radius = grains.radius;
  struct Candidate {
    std::uint32_t j;
    double dist2;
  };
  std::vector<Candidate> mine;
  for (std::size_t c0 = first_chunk; c0 < last_chunk; ++c0) {
    std::vector<Pair>& found = m_work.found[c0];
    found.clear();
    for (std::size_t i = c0 * search_chunk; i < std::min(n, (c0 + 1) * search_chunk); ++i) {
      const Vec2 ri = position[i];
      mine.clear();
      // Candidates j > i from the three rows of cells around i, whose images across the top
      // (bottom) boundary are shifted by +δ (−δ): the x range of cells to visit moves with them.
      box.for_each_adjacent_row(static_cast<int>(w.cell_of[i]) / nx, w.ny, [&](int row, double shift) {
        const int first = static_cast<int>(std::floor((ri.x - shift - reach) / wx));
        const int last = static_cast<int>(std::floor((ri.x - shift + reach) / wx));
        for (int c = first; c <= last && c < first + nx; ++c) {
          const std::size_t bin = static_cast<std::size_t>(row * nx + ((c % nx) + nx) % nx);
          for (std::uint32_t j = w.cell_start[bin]; j < w.cell_start[bin + 1]; ++j) {
            if (j <= i) continue;
            const double cutoff = radius[i] + radius[j] + m_skin;
            int image_row;
            const double dist2 = norm2(box.minimum_image_in_cell(position[j] - ri, image_row));
            if (dist2 < cutoff * cutoff) mine.push_back({j, dist2});
          }
        }
      });
      // A cell can be visited twice in a narrow cell; its grains then appear twice.
      std::sort(mine.begin(), mine.end(), [](const Candidate& u, const Candidate& v) { return u.j < v.j; });
      mine.erase(std::unique(mine.begin(), mine.end(),
                             [](const Candidate& u, const Candidate& v) { return u.j == v.j; }),
                 mine.end());
      for (const Candidate& c : mine) {
        Pair q;
        q.i = static_cast<std::uint32_t>(i);
        q.j = c.j;
        const double gap = std::sqrt(c.dist2) - (radius[i] + radius[c.j]);
        q.gap = static_cast<float>(gap);
        if (q.gap > gap) q.gap = std::nextafter(q.gap, -1.0f);  // rounded down
        // The spring and overlap of the pair, if it was listed before.
        const std::uint64_t k = pair_key(grains, q.i, q.j);
        const auto it = std::lower_bound(w.history.begin(), w.history.end(), k,
                                         [](const Work::History& u, std::uint64_t v) { return u.key < v; });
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

void NeighbourList::end_rebuild(const Grains& grains, const Box& box) {
  std::size_t total = 0;
  for (const auto& c : m_work.found) total += c.size();
  pairs.clear();
  pairs.reserve(total);
  for (const auto& c : m_work.found) pairs.insert(pairs.end(), c.begin(), c.end());
  finish(grains.size(), box.height());
}

void NeighbourList::restore(std::vector<Pair> saved, const Grains& grains, const Box& box) {
  const std::size_t n = grains.size();
  for (std::size_t e = 0; e < saved.size(); ++e)
    if (saved[e].i >= saved[e].j || saved[e].j >= n ||
        (e > 0 && saved[e].i / grain_block < saved[e - 1].i / grain_block))
      throw std::invalid_argument("the neighbour list is not grouped by the block of i with i < j");
  pairs = std::move(saved);
  finish(n, box.height());
}

void NeighbourList::restore_bookkeeping(std::vector<Vec2> saved_displacement, double reference_height,
                                        double strain_since_rebuild, double displacement_max) {
  if (saved_displacement.size() != displacement.size())
    throw std::invalid_argument("displacements of another number of grains");
  displacement = std::move(saved_displacement);
  m_reference_height = reference_height;
  m_strain_since_rebuild = strain_since_rebuild;
  m_displacement_max = displacement_max;
  // The check thresholds are not kept: which pairs are checked does not change the results,
  // only which ones are skipped as apart.
  std::fill(due.begin(), due.end(), -std::numeric_limits<double>::infinity());
}

void NeighbourList::finish(std::size_t n, double height) {
  const std::size_t count = pairs.size(), block_count = blocks(n);
  // Blocks of pairs by the grain block of i; within a block in list order (by i, then j: the
  // grains a block's pass reads stay close in memory).
  block_pair.assign(block_count + 1, 0);
  for (std::size_t p = 0; p < count; ++p) {
    const Pair& q = pairs[p];
    if (!(q.i < q.j) || q.j >= n || (p > 0 && q.i / grain_block < pairs[p - 1].i / grain_block))
      throw std::logic_error("the neighbour list is not grouped by the block of i with i < j");
    ++block_pair[q.i / grain_block + 1];
  }
  for (std::size_t b = 1; b < block_pair.size(); ++b) block_pair[b] += block_pair[b - 1];
  // The clock starts again; a pair is due for a distance check once the clock reaches its gap.
  m_clock = 0.0;
  due.resize(count);
  for (std::size_t p = 0; p < count; ++p) due[p] = pairs[p].gap;
  // A pair whose j lies in a later grain block than i is added to j after the pair loop,
  // from the per-grain list cross_offset / cross_slots (in pair order).
  cross_offset.assign(n + 1, 0);
  for (const Pair& q : pairs)
    if (q.i / grain_block != q.j / grain_block) ++cross_offset[q.j + 1];
  for (std::size_t k = 1; k <= n; ++k) cross_offset[k] += cross_offset[k - 1];
  const std::size_t crossing = cross_offset[n];
  cross_slots.resize(crossing);
  block_slot.assign(block_count + 1, 0);
  std::vector<std::uint32_t> fill(cross_offset.begin(), cross_offset.end() - 1);
  std::uint32_t slot = 0;
  for (Pair& q : pairs) {
    if (q.i / grain_block != q.j / grain_block) {
      cross_slots[fill[q.j]++] = slot;
      q.slot = slot++;
      ++block_slot[q.i / grain_block + 1];
    } else {
      q.slot = static_cast<std::uint32_t>(crossing + (q.i / grain_block + 1) * spare_stride);
    }
  }
  for (std::size_t b = 1; b < block_slot.size(); ++b) block_slot[b] += block_slot[b - 1];
  // Per block, the grains of later blocks its pairs read, and the cross slots its grains
  // receive, both ascending (a thread takes a suffix of the first, a prefix of the second).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> far, inbound;  // (block, grain or slot)
  for (const Pair& q : pairs)
    if (q.i / grain_block != q.j / grain_block) {
      far.emplace_back(q.i / grain_block, q.j);
      inbound.emplace_back(q.j / grain_block, q.slot);
    }
  const auto to_csr = [&](std::vector<std::pair<std::uint32_t, std::uint32_t>>& list,
                          std::vector<std::uint32_t>& offset, std::vector<std::uint32_t>& value) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    offset.assign(block_count + 1, 0);
    value.resize(list.size());
    for (std::size_t e = 0; e < list.size(); ++e) {
      ++offset[list[e].first + 1];
      value[e] = list[e].second;
    }
    for (std::size_t b = 1; b < offset.size(); ++b) offset[b] += offset[b - 1];
  };
  to_csr(far, far_offset, block_far);
  to_csr(inbound, inbound_offset, block_inbound);
  displacement.assign(n, Vec2{});
  m_reference_height = height;
  m_strain_since_rebuild = 0.0;
  m_displacement_max = 0.0;
  ++m_rebuilds;
}

bool NeighbourList::after_drift(const Box& from, const Box& to, const Moves& moves, double shear_rate,
                                double dt) {
  // The clock of the pair checks (ForcePass): a bound on how much closer any two grains
  // within R = d_max + skin of each other came in this step. Their separation r changed by
  // the difference of their displacements apart from the mean flow (each at most u), and by
  // the mean flow acting on r: the shear γ̇ dt s r_y and the dilation (s − 1) r_y, with
  // s = H'/H. So |Δr| ≤ 2u + (|γ̇| dt s + |s − 1|) R, and a pair apart by more than the
  // clock's advance since its last check is still apart (a pair farther than R must first
  // come within R). Images across the Lees–Edwards boundary follow the same law.
  const double s = to.height() / from.height();
  m_clock += 2.0 * std::sqrt(moves.step2) + (std::abs(shear_rate) * dt * s + std::abs(s - 1.0)) * m_reach;
  // Should a velocity ever be non-finite, every pair is checked (and the force pass reports).
  if (std::isnan(m_clock)) m_clock = std::numeric_limits<double>::infinity();
  m_strain_since_rebuild += std::abs(shear_rate * dt);
  // Over the steps since the rebuild, the separation of two grains changes by the difference
  // of their displacements apart from the mean flow (each at most U now, at most U_max since
  // the rebuild) and by the mean flow itself, the shear γ and the dilation s = H/H_ref − 1
  // acting on the separation. A pair that was not listed (|r| ≥ r_i + r_j + skin) is still
  // apart while
  //   skin ≥ 2U + 2 U_max γ + (γ (1 + s) + s) (d_max + skin).
  // Across the Lees–Edwards boundary the same holds: the image row moves with the mean flow.
  // (Measured in the laboratory frame instead, the mean flow γ̇H/2 at the top and bottom of a
  // tall cell would force a rebuild every few tens of steps.)
  const double gamma = m_strain_since_rebuild;
  const double dilation = std::abs(to.height() / m_reference_height - 1.0);
  const double affine = gamma * (1.0 + dilation) + dilation;
  // U enters twice: as the displacements' difference now, and through the shear of the
  // separation, which saw the largest U since the rebuild.
  const double peculiar = std::sqrt(moves.since_rebuild2);
  m_displacement_max = std::max(m_displacement_max, peculiar);
  const double moved = 2.0 * peculiar + 2.0 * m_displacement_max * gamma;
  return moved + affine * m_reach >= m_skin || !(affine < 0.5);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> NeighbourList::original_pairs(const Grains& grains) const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const Pair& q : pairs) {
    const std::uint32_t a = grains.original[q.i], b = grains.original[q.j];
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace gs::sim
