#include "frame.hpp"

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
    if (!(mass[k] > 0) || !std::isfinite(mass[k]))
      throw InputError(where(*this, k) + ": mass must be positive; got " + show(mass[k]));
  }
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
