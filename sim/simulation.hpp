// The gs-sim engine: polydisperse disks in a Lees–Edwards cell at imposed pressure and shear
// rate (SPEC §3), integrated with velocity Verlet.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "box.hpp"
#include "contact_law.hpp"
#include "frame.hpp"
#include "parameters.hpp"

namespace gs::sim {

/// A run that went numerically wrong (non-finite force, overlap beyond half a radius).
class Divergence : public std::runtime_error {
 public:
  Divergence(std::int64_t step, const std::string& what)
      : std::runtime_error("diverged at step " + std::to_string(step) + ": " + what), step(step) {}
  std::int64_t step;
};

/// State and dynamics of one run.
///
/// Conventions (docs/notation.md): positions in the primary cell [0, L) x [0, H); velocities in
/// the laboratory frame for x (mean flow v_x = γ̇ (y − H/2)); when H changes, y positions and
/// the mean flow follow the cell affinely. r_ij = r_j − r_i (minimum image through Box),
/// n = r_ij / |r_ij|, t = perp(n).
///
/// Determinism: pair forces are computed independently per pair and summed per grain in a fixed
/// order, and reductions use fixed blocks, so results do not depend on the thread count.
class Simulation {
 public:
  /// Random contact-free start at the initial solid fraction.
  explicit Simulation(const SimParameters& parameters);
  /// Start from a given configuration (e.g. a frame of an earlier run).
  Simulation(const SimParameters& parameters, const Frame& start);

  /// Advances one time step. Throws Divergence.
  void step();

  const SimParameters& parameters() const { return m_parameters; }
  const ContactScales& scales() const { return m_scales; }
  const Box& box() const { return m_box; }
  std::int64_t step_count() const { return m_step; }
  double time() const { return m_time; }
  double strain() const { return m_strain; }
  std::size_t size() const { return m_position.size(); }

  Frame frame() const;
  Observables observe() const;
  /// σ of the last force evaluation (row-major xx, xy, yx, yy), kinetic part included.
  const double* stress() const { return m_stress; }

  /// Holds the cell height fixed (no pressure control), for tests of the bare dynamics.
  void fix_height() { m_pressure_control = false; }

  /// Binary checkpoint of the complete dynamical state, so that a resumed run continues bit for
  /// bit. `extra` is opaque caller data (the journal size, the output schedule).
  void save_checkpoint(const std::string& path, const std::vector<std::int64_t>& extra) const;
  static Simulation load_checkpoint(const std::string& path, std::vector<std::int64_t>& extra);

  // Read access for tests and benchmarks.
  const std::vector<Vec2>& positions() const { return m_position; }
  const std::vector<Vec2>& velocities() const { return m_velocity; }
  const std::vector<Vec2>& forces() const { return m_force; }
  const std::vector<double>& torques() const { return m_torque; }
  const std::vector<double>& radii() const { return m_radius; }
  const std::vector<double>& masses() const { return m_mass; }
  std::vector<Vec2>& mutable_positions() { return m_position; }
  std::vector<Vec2>& mutable_velocities() { return m_velocity; }
  std::vector<double>& mutable_angular_velocities() { return m_omega; }
  /// Recomputes forces (after a test moved grains).
  void refresh() { rebuild_pairs(); compute_forces(); }
  /// Neighbour pairs (i < j) currently in the Verlet list.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbour_pairs() const;
  /// All pairs closer than r_i + r_j + skin, by brute force over every pair.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs() const;
  std::size_t rebuild_count() const { return m_rebuilds; }

 private:
  Simulation() = default;
  void initialise_derived();
  void random_start();
  void rebuild_pairs();
  /// Derives pair constants, result arrays and per-grain lists from m_pair_i/j/xi.
  void finish_pairs();
  bool needs_rebuild() const;
  void compute_forces();
  void drift();

  SimParameters m_parameters;
  ContactScales m_scales{};
  ContactLaw m_law{};
  Box m_box{1.0, 1.0};
  bool m_pressure_control = true;
  std::int64_t m_step = 0;
  double m_time = 0.0;
  double m_strain = 0.0;
  double m_height_rate = 0.0;  ///< dH/dt of the last step

  std::vector<Vec2> m_position, m_velocity, m_force;
  std::vector<double> m_omega, m_torque, m_radius, m_mass, m_inertia;
  std::vector<std::int64_t> m_id;

  // Verlet list: pairs i < j in (i, j) order, with their tangential spring and constants.
  std::vector<std::uint32_t> m_pair_i, m_pair_j;
  std::vector<double> m_pair_xi;
  std::vector<PairConstants> m_pair_constants;
  // Per-pair results of the last force evaluation.
  std::vector<Vec2> m_pair_force;       ///< on j from i
  std::vector<Vec2> m_pair_branch;      ///< r_ij
  std::vector<double> m_pair_fn, m_pair_ft, m_pair_h;
  // Pairs of each grain, CSR, each entry a pair index tagged with whether the grain is j.
  std::vector<std::uint32_t> m_grain_offset, m_grain_pairs;
  // Rebuild bookkeeping.
  std::vector<Vec2> m_reference;
  double m_lattice_drift = 0.0;  ///< |Δb| accumulated since the last rebuild
  std::size_t m_rebuilds = 0;

  double m_stress[4] = {0, 0, 0, 0};
};

}  // namespace gs::sim
