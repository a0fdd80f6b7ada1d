// Run parameters of gs-sim (docs/model.md), in reduced units d = m = P = 1.
#pragma once

#include <cstdint>
#include <string>

#include "frame.hpp"

namespace gs::sim {

/// Every parameter of the model (docs/model.md). Defaults follow the paper (Rognon et al.): k_n/P = 1e4, e = 0.1,
/// μ = 0.4, 20 % polydispersity; the cell and control defaults are justified in
/// docs/accuracy.md and docs/notation.md.
struct SimParameters {
  std::int64_t grains = 2000;
  double inertial_number = 0.1;    ///< I = γ̇ sqrt(m/P)
  double cohesion_number = 0.0;    ///< η = γ² / (2 k_n P)
  double strain = 20.0;            ///< total shear strain of the run
  std::uint64_t seed = 1;
  double stiffness = 1e4;          ///< k_n / P
  double stiffness_ratio = 0.5;    ///< k_t / k_n
  double friction = 0.4;           ///< Coulomb coefficient μ
  double restitution = 0.1;        ///< e of a binary collision, sets g_n per pair
  double diameter_min = 0.8;       ///< diameters uniform in [diameter_min, diameter_max] d
  double diameter_max = 1.2;
  double time_step = 0.02;         ///< dt / t_c, t_c the collision time of the lightest pair
  double pressure_damping = 50.0;  ///< g_P in sqrt(m P) units (docs/model.md: dH/dt = (σ_yy−P)L/g_P)
  double aspect_ratio = 1.0;       ///< L / H of the cell at the target solid fraction 0.8
  double initial_solid_fraction = 0.45;  ///< of the random, contact-free start
  double skin = 0.3;               ///< Verlet skin, d
  double frame_every = 0.5;        ///< strain between configurations written
  double observe_every = 0.01;     ///< strain between observable samples
  double checkpoint_every = 1.0;   ///< strain between checkpoints (file output only)
  /// Contact-law variants (ContactLaw): "elastic" limits friction by k_n h, "total" by the
  /// total normal force; dashpot_pull false clips k_n h + g_n dh/dt at 0.
  std::string coulomb_limit = "elastic";
  bool dashpot_pull = true;

  /// Throws UsageError naming the first bad parameter and its value.
  void validate() const;
  /// Text form for the archive's /parameters and the checkpoint.
  Parameters to_parameters() const;
  static SimParameters from_parameters(const Parameters& p);
};

/// Derived contact constants shared by the simulator, its tests and the benchmarks.
struct ContactScales {
  double shear_rate;       ///< γ̇ = I sqrt(P/m)
  double surface_energy;   ///< γ = sqrt(2 k_n P η)
  double damping_ratio;    ///< ζ = −ln e / sqrt(π² + ln² e)
  double collision_time;   ///< t_c of the lightest pair (smallest reduced mass)
  double stability_limit;  ///< largest stable dt: 2 / ω_max (normal or tangential mode)
  double dt;
};

/// Lightest pair: two grains of the smallest diameter, with the density of `density`.
ContactScales contact_scales(const SimParameters& p, double lightest_pair_mass);

}  // namespace gs::sim
