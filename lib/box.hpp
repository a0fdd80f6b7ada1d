// Box: the Lees–Edwards (bi-periodic, sheared) simulation cell. The only place that knows
// periodicity; every other module asks Box for wrapping and minimum images.
#pragma once

#include "vec2.hpp"

namespace gs {

/// Number of periodic boundaries a wrap crossed: +1 in y means the grain left through the top
/// (y ≥ H) and re-entered at the bottom; +1 in x means it left through the right edge.
struct Crossings {
  int x = 0;
  int y = 0;
  friend constexpr bool operator==(Crossings a, Crossings b) { return a.x == b.x && a.y == b.y; }
};

/// A lattice translation col a + row b of the Lees–Edwards lattice (a = (L, 0), b = (δ, H)).
struct ImageShift {
  int col = 0;
  int row = 0;
  friend constexpr bool operator==(ImageShift p, ImageShift q) { return p.col == q.col && p.row == q.row; }
  friend constexpr ImageShift operator+(ImageShift p, ImageShift q) { return {p.col + q.col, p.row + q.row}; }
  friend constexpr ImageShift operator-(ImageShift p, ImageShift q) { return {p.col - q.col, p.row - q.row}; }
};

/// Of the changes of a Lees–Edwards offset between two moments that differ from `raw` by
/// multiples of L (δ is kept in [−L/2, L/2), LAMMPS flips its tilt), the one nearest `expected`
/// (what the shear rate gives, γ̇ H Δt); NaN when even that one is a quarter of L or more from
/// it: moments too far apart to follow the cell.
double offset_change(double raw, double expected, double length);

/// Cell of length L (x, fixed) and height H (y, breathing) with Lees–Edwards offset δ.
///
/// Conventions (docs/notation.md):
///  * Primary cell: x ∈ [0, L), y ∈ [0, H).
///  * Lattice vectors a = (L, 0) and b = (δ, H): the image of the cell above is shifted by +δ in
///    x. The shear velocity of the image above is +γ̇H, so a grain that crosses the top boundary
///    re-enters at the bottom with x − δ and v_x − γ̇H (the simulator applies the velocity jump
///    from the returned Crossings).
///  * δ is kept in [−L/2, L/2); δ and δ + L describe the same lattice.
///  * Fractional (sheared) coordinates s = (s_x, s_y) with r = s_x a + s_y b.
/// Minimum image requires the interaction range below min(L, H)/2; that is the caller's contract.
class Box {
 public:
  /// Throws UsageError unless L > 0, H > 0 and δ is finite.
  Box(double length, double height, double offset = 0.0);

  double length() const { return m_length; }
  double height() const { return m_height; }
  double offset() const { return m_offset; }
  double area() const { return m_length * m_height; }

  /// δ wrapped into [−L/2, L/2).
  void set_offset(double offset);
  void set_height(double height);

  /// Moves r into the primary cell in place, y first (shifting x by −δ per top crossing).
  Crossings wrap(Vec2& r) const {
    if (contains(r)) return {};  // the common case
    return wrap_slow(r);
  }
  /// Shortest lattice-equivalent separation: y reduced first, then x (with the δ shift).
  Vec2 minimum_image(Vec2 dr) const;
  /// Minimum image that also returns the number of b-vectors subtracted (the image row).
  Vec2 minimum_image(Vec2 dr, int& image_row) const;

  /// Minimum image of the separation of two points of the primary cell (|dr_x| < L,
  /// |dr_y| < H), by comparisons instead of divisions: the simulator's hot path.
  Vec2 minimum_image_in_cell(Vec2 dr, int& image_row) const {
    image_row = 0;
    if (dr.y > 0.5 * m_height) {
      dr.y -= m_height;
      dr.x -= m_offset;
      image_row = 1;
    } else if (dr.y < -0.5 * m_height) {
      dr.y += m_height;
      dr.x += m_offset;
      image_row = -1;
    }
    if (dr.x > 0.5 * m_length) dr.x -= m_length;
    else if (dr.x < -0.5 * m_length) dr.x += m_length;
    return dr;
  }

  /// The lattice translation t with dr + t the minimum image of dr (the one minimum_image
  /// applies): the image of the point r_i + dr that lies nearest r_i is r_i + dr + t.
  ImageShift minimum_image_shift(Vec2 dr) const;
  /// col a + row b.
  Vec2 lattice_vector(ImageShift t) const {
    return {t.col * m_length + t.row * m_offset, t.row * m_height};
  }
  /// The image r + col a + row b of a point (x rounded as r_x + col L + row δ).
  Vec2 image(Vec2 r, ImageShift t) const {
    return {r.x + t.col * m_length + t.row * m_offset, r.y + t.row * m_height};
  }

  /// The one enumeration of Lees–Edwards images: calls visit(t) for every lattice translation
  /// t with |t.row| ≤ rows and |t.col| ≤ cols, row by row from the lowest, the identity
  /// included. With cols ≥ 3 and rows ≥ 1 the images cover a margin of min(L, H) around the
  /// primary cell for any δ ∈ [−L/2, L/2).
  template <class Visit>
  void for_each_image(int rows, int cols, Visit&& visit) const {
    for (int row = -rows; row <= rows; ++row)
      for (int col = -cols; col <= cols; ++col) visit(ImageShift{col, row});
  }

  /// The same enumeration on a grid of `rows` rows of cells over the primary cell: for the
  /// rows row − 1, row, row + 1 around `row`, calls visit(grid_row, x_shift) with the row
  /// wrapped into the grid and the x shift of its images (±δ across the top or bottom
  /// boundary, the translation ±b; 0 inside). Needs rows ≥ 3.
  template <class Visit>
  void for_each_adjacent_row(int row, int rows, Visit&& visit) const {
    for (int dy = -1; dy <= 1; ++dy) {
      const int r = row + dy;
      if (r == rows) visit(0, m_offset);
      else if (r == -1) visit(rows - 1, -m_offset);
      else visit(r, 0.0);
    }
  }

  /// The lattice translation that takes `from` to `image` (image − from = col a + row b, to
  /// round-off); for an image copy of a point made with lattice_vector.
  ImageShift shift_between(Vec2 from, Vec2 image) const;

  Vec2 to_fractional(Vec2 r) const;
  Vec2 from_fractional(Vec2 s) const;
  /// The image of r inside the parallelogram spanned by a = (L, 0) and b = (δ, H) (its
  /// fractional x wrapped into [0, 1), y kept): the cell as LAMMPS and OVITO draw a triclinic box.
  Vec2 in_parallelogram(Vec2 r) const;

  /// True when r lies in the primary cell.
  bool contains(Vec2 r) const {
    return r.x >= 0 && r.x < m_length && r.y >= 0 && r.y < m_height;
  }

  friend bool operator==(const Box& a, const Box& b) {
    return a.m_length == b.m_length && a.m_height == b.m_height && a.m_offset == b.m_offset;
  }

 private:
  Crossings wrap_slow(Vec2& r) const;
  double m_length;
  double m_height;
  double m_offset;
};

}  // namespace gs
