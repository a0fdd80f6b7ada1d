#include "frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "error.hpp"

namespace gs {

void ContactList::clear() {
  i.clear();
  j.clear();
  normal_force.clear();
  tangential_force.clear();
  overlap.clear();
}

void ContactList::reserve(std::size_t n) {
  i.reserve(n);
  j.reserve(n);
  normal_force.reserve(n);
  tangential_force.reserve(n);
  overlap.reserve(n);
}

void ContactList::push_back(std::uint32_t a, std::uint32_t b, double fn, double ft, double h) {
  i.push_back(a);
  j.push_back(b);
  normal_force.push_back(fn);
  tangential_force.push_back(ft);
  overlap.push_back(h);
}

namespace {

std::string where(const Frame& f, std::size_t k) {
  return "frame at step " + std::to_string(f.step) + ", particle " + std::to_string(k) +
         (k < f.id.size() ? " (id " + std::to_string(f.id[k]) + ")" : "");
}

void check_size(const Frame& f, std::size_t size, const char* field) {
  if (size != f.size())
    throw InputError("frame at step " + std::to_string(f.step) + ": field " + field + " has " +
                     std::to_string(size) + " entries for " + std::to_string(f.size()) +
                     " particles");
}

}  // namespace

void check_offset(double length, double offset, std::int64_t step) {
  // Stored wrapped into [−L/2, L/2); far outside, its rounding would move every image.
  if (!(std::abs(offset) <= 0.5 * length * (1 + 1e-12)))
    throw InputError("frame at step " + std::to_string(step) + ": Lees-Edwards offset " + show(offset) +
                     " outside [-L/2, L/2] (L = " + show(length) + ")");
}

void FrameOrder::check(std::int64_t step, double time, double strain, std::size_t grains, bool frame) {
  const std::string what = frame ? "frame" : "observables";
  if (m_records > 0) {
    if (step < m_step || (frame && step == m_step && m_last_was_observables))
      throw InputError(what + " at step " + std::to_string(step) + " after a record at step " + std::to_string(m_step) +
                       ": records out of step order");
    if (time < m_time || strain < m_strain)
      throw InputError(what + " at step " + std::to_string(step) + ": time " + show(time) + " or strain " +
                       show(strain) + " runs backwards (from " + show(m_time) + ", " + show(m_strain) + ")");
  }
  if (frame) {
    if (m_grains != 0 && grains != m_grains)
      throw InputError("frame at step " + std::to_string(step) + " has " + std::to_string(grains) +
                       " grains where the run's first frame has " + std::to_string(m_grains));
    m_grains = grains;
  }
  m_step = step;
  m_time = time;
  m_strain = strain;
  m_last_was_observables = !frame;
  ++m_records;
}

void Frame::validate() const {
  check_size(*this, velocity.size(), "velocity");
  check_size(*this, angular_velocity.size(), "angular_velocity");
  check_size(*this, radius.size(), "radius");
  check_size(*this, mass.size(), "mass");
  check_size(*this, id.size(), "id");
  if (!local_solid_fraction.empty()) check_size(*this, local_solid_fraction.size(), "local_solid_fraction");
  for (std::size_t k = 0; k < local_solid_fraction.size(); ++k)
    if (!(local_solid_fraction[k] >= 0) || !std::isfinite(local_solid_fraction[k]))
      throw InputError(where(*this, k) + ": local solid fraction must be finite and >= 0; got " +
                       show(local_solid_fraction[k]));
  if (!image.empty()) check_size(*this, image.size(), "image");
  // A grain cannot have crossed the cell more often than a double counts exactly.
  constexpr std::int64_t most_crossings = std::int64_t{1} << 40;
  for (std::size_t k = 0; k < image.size(); ++k)
    if (std::abs(image[k].x) > most_crossings || std::abs(image[k].y) > most_crossings)
      throw InputError(where(*this, k) + ": image count (" + std::to_string(image[k].x) + ", " +
                       std::to_string(image[k].y) + ") beyond 2^40 crossings");
  if (!std::isfinite(time) || !std::isfinite(strain))
    throw InputError("frame at step " + std::to_string(step) + ": non-finite time or strain");
  for (std::size_t k = 0; k < size(); ++k) {
    const Vec2 r = position[k];
    if (!is_finite(r))
      throw InputError(where(*this, k) + ": non-finite position (" + show(r.x) + ", " +
                       show(r.y) + ")");
    if (!box.contains(r))
      throw InputError(where(*this, k) + ": position (" + show(r.x) + ", " + show(r.y) +
                       ") outside the cell [0, " + show(box.length()) + ") x [0, " +
                       show(box.height()) + ")");
    if (!is_finite(velocity[k]))
      throw InputError(where(*this, k) + ": non-finite velocity (" + show(velocity[k].x) + ", " +
                       show(velocity[k].y) + ")");
    if (!std::isfinite(angular_velocity[k]))
      throw InputError(where(*this, k) + ": non-finite angular velocity " +
                       show(angular_velocity[k]));
    if (!(radius[k] > 0) || !std::isfinite(radius[k]))
      throw InputError(where(*this, k) + ": radius must be positive; got " + show(radius[k]));
    // A disk wider than half the periodic cell would overlap its own image.
    if (!(radius[k] < 0.5 * std::min(box.length(), box.height())))
      throw InputError(where(*this, k) + ": radius " + show(radius[k]) + " is not below half the cell's smaller side (" +
                       show(0.5 * std::min(box.length(), box.height())) + ")");
    if (!(mass[k] > 0) || !std::isfinite(mass[k]))
      throw InputError(where(*this, k) + ": mass must be positive; got " + show(mass[k]));
  }
  // Ids: each grain's own, non-negative.
  std::vector<std::int64_t> ids = id;
  std::sort(ids.begin(), ids.end());
  if (!ids.empty() && ids.front() < 0)
    throw InputError("frame at step " + std::to_string(step) + ": grain id " + std::to_string(ids.front()) + " is negative");
  if (const auto twice = std::adjacent_find(ids.begin(), ids.end()); twice != ids.end())
    throw InputError("frame at step " + std::to_string(step) + ": grain id " + std::to_string(*twice) + " appears twice");
  const std::size_t c = contacts.size();
  if (contacts.j.size() != c || contacts.normal_force.size() != c ||
      contacts.tangential_force.size() != c || contacts.overlap.size() != c)
    throw InputError("frame at step " + std::to_string(step) + ": contact arrays differ in length");
  for (std::size_t k = 0; k < c; ++k) {
    if (!(contacts.i[k] < contacts.j[k]) || contacts.j[k] >= size())
      throw InputError("frame at step " + std::to_string(step) + ", contact " +
                       std::to_string(k) + ": pair (" + std::to_string(contacts.i[k]) + ", " +
                       std::to_string(contacts.j[k]) + ") needs i < j < N = " +
                       std::to_string(size()));
    if (!std::isfinite(contacts.normal_force[k]) || !std::isfinite(contacts.tangential_force[k]) ||
        !std::isfinite(contacts.overlap[k]))
      throw InputError("frame at step " + std::to_string(step) + ", contact " +
                       std::to_string(k) + ": non-finite force or overlap");
  }
}

}  // namespace gs
