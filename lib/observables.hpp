// The observables of a frame (docs/notation.md), in one home: what the engine samples from its
// state and what an imported frame gets from its grains and contacts are summed here, grain by
// grain in the order given, so that both are the same numbers for the same grains.
#pragma once

#include <array>
#include <cstddef>
#include <numbers>

#include "box.hpp"
#include "vec2.hpp"

namespace gs {

/// δv of a grain about the mean flow v_x = γ̇ (y − H/2).
inline Vec2 peculiar_velocity(Vec2 position, Vec2 velocity, double shear_rate, double half_height) {
  return {velocity.x - shear_rate * (position.y - half_height), velocity.y};
}

/// The grains' part: Σ m δv ⊗ δv (row-major xx, xy, yx, yy, not divided by the area), the
/// kinetic energy Σ m δv² / 2 about the mean flow, and the grains' area Σ π r².
struct GrainSums {
  std::array<double, 4> kinetic{0, 0, 0, 0};
  double energy = 0.0, area = 0.0;

  void add(Vec2 position, Vec2 velocity, double mass, double radius, double shear_rate, double half_height) {
    const Vec2 dv = peculiar_velocity(position, velocity, shear_rate, half_height);
    kinetic[0] += mass * dv.x * dv.x;
    kinetic[1] += mass * dv.x * dv.y;
    kinetic[2] += mass * dv.y * dv.x;
    kinetic[3] += mass * dv.y * dv.y;
    energy += 0.5 * mass * norm2(dv);
    area += std::numbers::pi * radius * radius;
  }
};

/// ν = Σ π r² / (L H).
inline double solid_fraction(const GrainSums& sums, const Box& box) { return sums.area / box.area(); }
/// z = 2 N_c / N (0 without grains).
inline double coordination(std::size_t contacts, std::size_t grains) {
  return grains ? 2.0 * static_cast<double>(contacts) / static_cast<double>(grains) : 0.0;
}

/// μ* = ⟨S⟩ / ⟨P⟩ with S = −σ_xy: a ratio of means, the one estimator of every report (gs-sim's
/// summary, rheology, network's ratio of totals). The mean of S/P is biased where P fluctuates.
inline double effective_friction(double mean_shear_stress, double mean_pressure) {
  return mean_shear_stress / mean_pressure;
}

}  // namespace gs
