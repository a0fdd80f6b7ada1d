// Frame, ContactList and Observables: the data that travels between gs-sim and gs-analyze.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "box.hpp"
#include "vec2.hpp"

namespace gs {

/// Contacts of one configuration, one entry per touching pair with i < j (indices into the
/// frame's arrays). normal_force is f_n (positive = repulsive, cohesion included),
/// tangential_force is the component of the force on j from i along t = perp(n),
/// n = r_ij / |r_ij|, r_ij = r_j − r_i (minimum image); overlap is h = r_i + r_j − |r_ij|.
struct ContactList {
  std::vector<std::uint32_t> i;
  std::vector<std::uint32_t> j;
  std::vector<double> normal_force;
  std::vector<double> tangential_force;
  std::vector<double> overlap;

  std::size_t size() const { return i.size(); }
  void clear();
  void reserve(std::size_t n);
  void push_back(std::uint32_t a, std::uint32_t b, double fn, double ft, double h);
  bool operator==(const ContactList&) const = default;
};

/// The image counts of a grain (H5MD's `image`): its unwrapped position is
/// r + x a + y b in the frame's lattice, a = (L, 0), b = (δ, H) (docs/trajectory-format.md,
/// "Image counts"). Crossing the top boundary adds 1 to y (and the wrap shifts x by −δ, which
/// y b gives back); the right boundary adds 1 to x; when δ is brought back into [−L/2, L/2) by
/// −L, x gains y, so that the unwrapped position is continuous in time.
struct Image {
  std::int64_t x = 0;
  std::int64_t y = 0;
  bool operator==(const Image&) const = default;
};

/// One configuration of N grains in a Lees–Edwards box at a given step.
/// Invariants checked by validate(): all arrays have N entries; positions are inside the primary
/// cell; radii and masses are positive; every value is finite; contacts have i < j < N.
struct Frame {
  std::int64_t step = 0;
  double time = 0.0;
  double strain = 0.0;  ///< cumulative shear strain γ = ∫ γ̇ dt
  Box box{1.0, 1.0, 0.0};
  std::vector<Vec2> position;
  std::vector<Vec2> velocity;
  std::vector<double> angular_velocity;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<std::int64_t> id;
  ContactList contacts;
  /// Optional per-grain local solid fraction ν_i from a radical tessellation (empty when the
  /// frame has not been tessellated; otherwise N entries, 0 for hidden grains).
  std::vector<double> local_solid_fraction;
  /// Optional per-grain image counts (empty when the run or the engine that wrote it did not
  /// track them; otherwise N entries).
  std::vector<Image> image;
  /// The unwrapped position of grain k (needs image counts).
  Vec2 unwrapped(std::size_t k) const {
    const Vec2 r = position[k];
    const double ix = static_cast<double>(image[k].x), iy = static_cast<double>(image[k].y);
    return {r.x + ix * box.length() + iy * box.offset(), r.y + iy * box.height()};
  }

  std::size_t size() const { return position.size(); }
  /// Throws InputError naming the first offending particle, field and value.
  void validate() const;
  bool operator==(const Frame&) const = default;
};

/// The class of a pointer to member (Frame or ContactList).
template <class M>
struct MemberOwner;
template <class T, class C>
struct MemberOwner<T C::*> {
  using type = C;
};

/// The arrays of a Frame, each once (the one list of a frame's fields): its member, whether it
/// has a row per grain or per contact, and where an archive keeps it (schema.hpp; `column` 0 or
/// 1 of /contacts/pair, −1 for a whole dataset). The stream codec writes them in this order and
/// the archive writer and reader walk them (docs/trajectory-format.md); a new array of a frame
/// is a new row here and in the schema.
struct FrameArray {
  using Member = std::variant<std::vector<Vec2> Frame::*, std::vector<double> Frame::*,
                              std::vector<std::int64_t> Frame::*, std::vector<Image> Frame::*,
                              std::vector<std::uint32_t> ContactList::*,
                              std::vector<double> ContactList::*>;
  std::string_view dataset;
  int column;
  Member member;
  bool fixed;     ///< the same in every frame of a run: an archive stores it once ([N])
  bool optional;  ///< empty, or a row per grain (ν_i of a tessellated run, image counts)
  /// The stream minor version that added the array (docs/trajectory-format.md): a stream of an
  /// older minor version has no record of it.
  unsigned since_minor = 0;
  bool per_contact() const { return member.index() >= 4; }
};

// clang-format off
inline constexpr std::array<FrameArray, 13> frame_arrays{{
  {"/particles/disks/position/value",         -1, &Frame::position,         false, false},
  {"/particles/disks/velocity/value",         -1, &Frame::velocity,         false, false},
  {"/particles/disks/angular_velocity/value", -1, &Frame::angular_velocity, false, false},
  {"/particles/disks/radius",                 -1, &Frame::radius,           true,  false},
  {"/particles/disks/mass",                   -1, &Frame::mass,             true,  false},
  {"/particles/disks/id",                     -1, &Frame::id,               true,  false},
  {"/contacts/pair",                           0, &ContactList::i,          false, false},
  {"/contacts/pair",                           1, &ContactList::j,          false, false},
  {"/contacts/normal_force",                  -1, &ContactList::normal_force,     false, false},
  {"/contacts/tangential_force",              -1, &ContactList::tangential_force, false, false},
  {"/contacts/overlap",                       -1, &ContactList::overlap,          false, false},
  {"/particles/disks/local_solid_fraction/value", -1, &Frame::local_solid_fraction, false, true},
  {"/particles/disks/image/value",            -1, &Frame::image,            false, true, 1},
}};
// clang-format on

/// Calls visit(vector) with the frame's array of a row (a std::vector<T>&, T its element).
template <class F, class Visit>
decltype(auto) visit_array(F& frame, const FrameArray& array, Visit&& visit) {
  return std::visit(
      [&](auto member) -> decltype(auto) {
        using Owner = typename MemberOwner<decltype(member)>::type;
        if constexpr (std::is_same_v<Owner, ContactList>)
          return visit(frame.contacts.*member);
        else
          return visit(frame.*member);
      },
      array.member);
}

/// Calls visit(array of a, array of b) with the same row's array of two frames.
template <class A, class B, class Visit>
decltype(auto) visit_arrays(A& a, B& b, const FrameArray& array, Visit&& visit) {
  return std::visit(
      [&](auto member) -> decltype(auto) {
        using Owner = typename MemberOwner<decltype(member)>::type;
        if constexpr (std::is_same_v<Owner, ContactList>)
          return visit(a.contacts.*member, b.contacts.*member);
        else
          return visit(a.*member, b.*member);
      },
      array.member);
}

/// Instantaneous observables (docs/notation.md): σ (row-major xx, xy, yx, yy), P = σ_yy, ν, H, γ, z, E_k.
struct Observables {
  std::int64_t step = 0;
  double time = 0.0;
  double strain = 0.0;
  double stress[4] = {0, 0, 0, 0};
  double pressure = 0.0;
  double solid_fraction = 0.0;
  double height = 0.0;
  double coordination = 0.0;
  double kinetic_energy = 0.0;
  bool operator==(const Observables&) const = default;
};

/// Throws InputError unless a frame's stored Lees–Edwards offset lies in [−L/2, L/2] (the
/// readers check it before Box wraps it).
void check_offset(double length, double offset, std::int64_t step);

/// The order of a run's records as a reader meets them (docs/trajectory-format.md): steps in
/// order (at equal steps a frame before its observables), time and strain never backwards,
/// every frame with the first one's grain count. check() throws InputError naming the record.
class FrameOrder {
 public:
  void check(std::int64_t step, double time, double strain, std::size_t grains, bool frame);

 private:
  std::uint64_t m_records = 0;
  std::int64_t m_step = 0;
  double m_time = 0.0, m_strain = 0.0;
  std::size_t m_grains = 0;
  bool m_last_was_observables = false;
};

/// Run configuration, seed, version and command line as ordered key → value text.
using Parameters = std::map<std::string, std::string>;

}  // namespace gs
