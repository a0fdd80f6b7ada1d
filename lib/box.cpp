#include "box.hpp"

#include <climits>

#include <cmath>
#include <cstdio>

#include "error.hpp"

namespace gs {

std::string show(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string brief(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

Box::Box(double length, double height, double offset) : m_length(length), m_height(height) {
  if (!(length > 0) || !std::isfinite(length))
    throw UsageError("Box requires L > 0; got L = " + show(length));
  if (!(height > 0) || !std::isfinite(height))
    throw UsageError("Box requires H > 0; got H = " + show(height));
  if (!std::isfinite(offset)) throw UsageError("Box requires a finite offset; got " + show(offset));
  set_offset(offset);
}

void Box::set_offset(double offset) {
  // Far from the cell (damaged input), first the exact remainder: the formula below would lose
  // the result in the rounding of offset / L.
  if (!(std::abs(offset) <= 4.0 * m_length)) offset = std::fmod(offset, m_length);
  m_offset = offset - m_length * std::floor(offset / m_length + 0.5);
  if (m_offset >= 0.5 * m_length) m_offset -= m_length;  // round-off at the upper end
}

void Box::set_height(double height) {
  if (!(height > 0) || !std::isfinite(height))
    throw UsageError("Box requires H > 0; got H = " + show(height));
  m_height = height;
}

namespace {
/// The number of crossings as an int, saturated: a point thrown farther than 2^31 cells (a run
/// that diverged) must not make the conversion undefined; the caller finds it outside the cell.
int crossings(double n) {
  constexpr double limit = 2147483647.0;
  return n >= limit ? INT_MAX : n <= -limit ? INT_MIN : static_cast<int>(n);
}
}  // namespace

double offset_change(double raw, double expected, double length) {
  const double change = raw - length * std::round((raw - expected) / length);
  return std::abs(change - expected) < 0.25 * length ? change : NAN;
}

Crossings Box::wrap_slow(Vec2& r) const {
  Crossings c;
  const double ny = std::floor(r.y / m_height);
  if (ny != 0.0) {
    r.y -= ny * m_height;
    r.x -= ny * m_offset;
    c.y = crossings(ny);
  }
  if (r.y >= m_height && c.y < INT_MAX) {  // a tiny negative y rounds up to exactly H: one more crossing
    r.y -= m_height;
    r.x -= m_offset;
    c.y += 1;
  }
  const double nx = std::floor(r.x / m_length);
  if (nx != 0.0) {
    r.x -= nx * m_length;
    c.x = crossings(nx);
  }
  if (r.x >= m_length && c.x < INT_MAX) {
    r.x -= m_length;
    c.x += 1;
  }
  return c;
}

Vec2 Box::minimum_image(Vec2 dr) const {
  int row;
  return minimum_image(dr, row);
}

Vec2 Box::minimum_image(Vec2 dr, int& image_row) const {
  const double ny = std::nearbyint(dr.y / m_height);
  dr.y -= ny * m_height;
  dr.x -= ny * m_offset;
  dr.x -= m_length * std::nearbyint(dr.x / m_length);
  image_row = static_cast<int>(ny);
  return dr;
}

ImageShift Box::minimum_image_shift(Vec2 dr) const {
  // The same steps as minimum_image: first rows of b, then columns of a.
  const double ny = std::nearbyint(dr.y / m_height);
  const double x = dr.x - ny * m_offset;
  const double nx = std::nearbyint(x / m_length);
  return {-static_cast<int>(nx), -static_cast<int>(ny)};
}

ImageShift Box::shift_between(Vec2 from, Vec2 image) const {
  const double row = std::nearbyint((image.y - from.y) / m_height);
  const double col = std::nearbyint((image.x - from.x - row * m_offset) / m_length);
  return {static_cast<int>(col), static_cast<int>(row)};
}

Vec2 Box::to_fractional(Vec2 r) const {
  const double sy = r.y / m_height;
  return {(r.x - m_offset * sy) / m_length, sy};
}

Vec2 Box::from_fractional(Vec2 s) const {
  return {s.x * m_length + s.y * m_offset, s.y * m_height};
}

Vec2 Box::in_parallelogram(Vec2 r) const {
  Vec2 s = to_fractional(r);
  s.x -= std::floor(s.x);
  return from_fractional(s);
}

}  // namespace gs
