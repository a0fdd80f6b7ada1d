// Every pair of points of a Lees–Edwards cell closer than a reach, on a grid of cells: the
// search behind the grain-pair correlation and the pair correlation g(r) (docs/structure.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "box.hpp"
#include "vec2.hpp"

namespace gs::analyze {

/// The points sorted by grid cell, cells at least `reach` wide: a point's partners within reach
/// lie in the 3 x 3 cells around it (the rows above and below shifted by ±δ across the
/// boundary). With fewer than 3 cells a side the neighbourhoods would overlap, and every pair
/// is tried instead. The reach must stay below half the smaller cell side, where the minimum
/// image is unique (the caller's contract).
///
/// Points are visited by their slot in the sorted order (`order()[slot]` is the point's index),
/// so that a caller copies what it needs of each point in that order: a cell's neighbours are
/// then near in memory (scattered in the frame's order, a million grains ran 2.4 times slower
/// per grain than 10⁵).
class CellPairs {
 public:
  CellPairs(const Box& box, const std::vector<Vec2>& position, double reach)
      : m_nx(cells_across(box.length(), reach)), m_ny(cells_across(box.height(), reach)) {
    const std::size_t n = position.size();
    m_order.resize(n);
    if (brute_force()) {
      for (std::size_t k = 0; k < n; ++k) m_order[k] = static_cast<std::uint32_t>(k);
      m_position = position;
      return;
    }
    m_wx = box.length() / m_nx;
    m_wy = box.height() / m_ny;
    std::vector<std::uint32_t> cell(n);
    m_start.assign(static_cast<std::size_t>(m_nx) * m_ny + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const int cx = std::clamp(column(position[k].x), 0, m_nx - 1);
      const int cy = std::clamp(static_cast<int>(position[k].y / m_wy), 0, m_ny - 1);
      cell[k] = static_cast<std::uint32_t>(cy * m_nx + cx);
      ++m_start[cell[k] + 1];
    }
    for (std::size_t c = 1; c < m_start.size(); ++c) m_start[c] += m_start[c - 1];
    m_position.resize(n);
    std::vector<std::uint32_t> fill(m_start.begin(), m_start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t at = fill[cell[k]]++;
      m_order[at] = static_cast<std::uint32_t>(k);
      m_position[at] = position[k];
    }
  }

  /// order()[slot]: the index of the point in a slot.
  const std::vector<std::uint32_t>& order() const { return m_order; }
  /// The points in slot order.
  const std::vector<Vec2>& positions() const { return m_position; }

  /// Calls visit(a, b) for every pair of slots a < b whose cells neighbour (every pair when
  /// the grid is too coarse), each pair once, in a fixed order; the caller measures the
  /// distance (box.minimum_image) and drops what lies beyond its reach.
  template <class Visit>
  void for_each(const Box& box, Visit&& visit) const {
    const auto n = static_cast<std::uint32_t>(m_position.size());
    if (brute_force()) {
      for (std::uint32_t a = 0; a < n; ++a)
        for (std::uint32_t b = a + 1; b < n; ++b) visit(a, b);
      return;
    }
    for (int row = 0; row < m_ny; ++row)
      for (int col = 0; col < m_nx; ++col) {
        const auto here = static_cast<std::size_t>(row * m_nx + col);
        for (std::uint32_t a = m_start[here]; a < m_start[here + 1]; ++a)
          box.for_each_adjacent_row(row, m_ny, [&](int r, double shift) {
            // The row's images lie shifted by `shift`: its columns around x − shift.
            const int centre = column(m_position[a].x - shift);
            for (int dc = -1; dc <= 1; ++dc) {
              const int c = ((centre + dc) % m_nx + m_nx) % m_nx;
              const auto at = static_cast<std::size_t>(r * m_nx + c);
              for (std::uint32_t o = std::max(m_start[at], a + 1); o < m_start[at + 1]; ++o) visit(a, o);
            }
          });
      }
  }

 private:
  /// Cells of at least `reach` across `side`; at most 4096 (wider cells are still right).
  static int cells_across(double side, double reach) {
    const double cells = side / reach;
    return cells < 4096.0 ? static_cast<int>(cells) : 4096;
  }
  bool brute_force() const { return m_nx < 3 || m_ny < 3; }
  int column(double x) const { return static_cast<int>(std::floor(x / m_wx)); }

  int m_nx, m_ny;
  double m_wx = 0.0, m_wy = 0.0;
  std::vector<std::uint32_t> m_order, m_start;
  std::vector<Vec2> m_position;
};

}  // namespace gs::analyze
