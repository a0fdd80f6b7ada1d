// The grains of a run: per-grain arrays in the engine's internal (spatially sorted) order, and
// the one-line view of each grain that the force pass reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "frame.hpp"
#include "vec2.hpp"

namespace gs::sim {

/// What the drift and the totals read of a grain's mass, in one place: one stream instead of
/// three.
struct Inertia {
  double inverse_mass, inverse_inertia, mass;
};

/// What the pair loop reads of a grain, in one cache line; written by the drift. During a run
/// (Simulation::advance) it is also the home of the grain's position, velocity and ω, which the
/// drift and the totals update here (Grains::sync_from_views copies them back).
struct alignas(64) GrainView {
  Vec2 position{};
  Vec2 velocity{};      ///< at t + dt/2 in the pair loop (velocity Verlet), t + dt after totals
  Vec2 velocity_end{};  ///< predicted at t + dt with the last forces
  double omega = 0.0;   ///< ω (the pair loop takes ω r)
  double radius = 0.0;
};

/// Per-grain state. Index k is the internal order; original[k] is the grain's index in the
/// frames the run reads and writes.
struct Grains {
  std::vector<Vec2> position, velocity, force;
  std::vector<double> omega, torque, radius, mass;
  std::vector<Inertia> inertia;
  std::vector<std::int64_t> id;
  std::vector<Image> image;  ///< image counts (Frame::image), kept by the drift's wrap
  std::vector<std::uint32_t> original;
  std::vector<GrainView> view;

  std::size_t size() const { return position.size(); }

  /// Inverse masses and moments of inertia (disks) from mass and radius; forces and torques 0.
  void set_inertia();
  /// Reorders every array: the grain at internal index order[k] moves to k. The views keep
  /// each grain's predicted end-of-step velocity (made from forces that `force` holds only at
  /// the end of an advance); the rest of each view is refreshed.
  void permute(const std::vector<std::uint32_t>& order, double dt);
  /// Refreshes view[k] from the arrays, predicting the end-of-step velocity with a half kick.
  void refresh_view(std::size_t k, double dt);
  /// Copies position, velocity and ω back from the views (their home during a run).
  void sync_from_views();

  template <class T>
  std::vector<T> original_order(const std::vector<T>& internal) const {
    std::vector<T> out(internal.size());
    for (std::size_t k = 0; k < internal.size(); ++k) out[original[k]] = internal[k];
    return out;
  }
};

}  // namespace gs::sim
