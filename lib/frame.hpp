// Frame, ContactList and Observables: the data that travels between gs-sim and gs-analyze.
#pragma once

#include <cstdint>
#include <map>
#include <string>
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

  std::size_t size() const { return position.size(); }
  /// Throws InputError naming the first offending particle, field and value.
  void validate() const;
  bool operator==(const Frame&) const = default;
};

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

/// Run configuration, seed, version and command line as ordered key → value text.
using Parameters = std::map<std::string, std::string>;

}  // namespace gs
