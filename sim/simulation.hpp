// The gs-sim engine: polydisperse disks in a Lees–Edwards cell at imposed pressure and shear
// rate (docs/model.md), integrated with velocity Verlet. Simulation composes the parts, each of
// which owns its state: the grains (grains.hpp), the Verlet list (neighbour_list.hpp), the force
// pass over it (force_pass.hpp) with the contact law (contact_law.hpp), the cell's motion
// (cell_control.hpp), the threads of an advance (team.hpp) and the checkpoint codec
// (checkpoint.cpp). The run driver (run_driver.hpp) schedules output apart from the physics.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "box.hpp"
#include "cell_control.hpp"
#include "contact_law.hpp"
#include "divergence.hpp"
#include "force_pass.hpp"
#include "frame.hpp"
#include "grains.hpp"
#include "neighbour_list.hpp"
#include "run_parameters.hpp"

namespace gs::sim {

class Team;
class CheckpointCodec;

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
  void step() { advance(1); }
  /// Advances `steps` time steps in one parallel region (the threads of OpenMP), as `steps`
  /// calls of step() would, bit for bit. Throws Divergence, with the state of the failed step.
  void advance(std::int64_t steps);

  const SimParameters& parameters() const { return m_parameters; }
  const ContactScales& scales() const { return m_scales; }
  const Box& box() const { return m_box; }
  std::int64_t step_count() const { return m_step; }
  double time() const { return m_time; }
  double strain() const { return m_strain; }
  std::size_t size() const { return m_grains.size(); }

  Frame frame() const;
  Observables observe() const;
  /// σ of the last force evaluation (row-major xx, xy, yx, yy), kinetic part included.
  const double* stress() const { return m_stress; }

  /// Holds the cell height fixed (no pressure control), for tests of the bare dynamics.
  void fix_height() { m_control.fix_height(); }
  /// The pressure control's loop gain λ at the last step (CellControl::loop_gain): how strongly
  /// the dashpots answer the cell's own rate; the explicit update diverges above 1.
  double pressure_loop_gain() const { return m_control.loop_gain(m_box, m_rate_gain); }
  /// dH/dt of the last step.
  double height_rate() const { return m_height_rate; }
  /// The explicit update of the height, which ignores the dashpots' response to the cell's
  /// rate; only to measure the loop it leaves (tests/bench/pressure_loop.cpp).
  void use_explicit_pressure_update() { m_control.set_rate_response(false); }

  /// Binary checkpoint of the complete dynamical state, so that a resumed run continues bit for
  /// bit. `extra` is opaque caller data (the journal size).
  void save_checkpoint(const std::string& path, const std::vector<std::int64_t>& extra) const;
  static Simulation load_checkpoint(const std::string& path, std::vector<std::int64_t>& extra);

  // Read access for tests and benchmarks, in the grains' original order (frame order).
  std::vector<Vec2> positions() const { return m_grains.original_order(m_grains.position); }
  std::vector<Vec2> velocities() const { return m_grains.original_order(m_grains.velocity); }
  std::vector<Vec2> forces() const { return m_grains.original_order(m_grains.force); }
  std::vector<double> radii() const { return m_grains.original_order(m_grains.radius); }
  std::vector<double> masses() const { return m_grains.original_order(m_grains.mass); }
  /// Neighbour pairs (i < j, original indices, sorted) currently in the Verlet list.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbour_pairs() const {
    return m_list.original_pairs(m_grains);
  }
  /// All pairs closer than r_i + r_j + skin, by brute force over every pair and image
  /// (original indices).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs() const;
  std::size_t rebuild_count() const { return m_list.rebuilds(); }

 private:
  friend class CheckpointCodec;
  Simulation() = default;
  /// The law, the scales and the list's reach from the parameters and the grains; throws
  /// ParameterError if the time step or the cell cannot work.
  void initialise_derived();
  /// After the list changed: the pairs' constants and the force sums' layout.
  void adopt_list();
  void rebuild_pairs();
  /// The pair forces, the grains' totals and the stress, on one thread (the start of a run).
  void compute_forces();
  CellMotion motion() const { return {m_box, m_scales.shear_rate, m_height_rate, m_scales.dt}; }
  ForcePass::Sum* sums() { return m_forces.sum.data(); }

  // The phases of an advance (simulation.cpp), run by every thread of `team`.
  struct Thread;
  void run_thread(Team& team, Thread& me, std::int64_t steps);
  bool open_advance(Team& team, Thread& me);
  bool decide_rebuild(Team& team, Thread& me);
  bool rebuild_together(Team& team, int t);
  bool close_step(Team& team, Thread& me, std::int64_t s, std::int64_t steps);

  // Velocity Verlet over the grains (integration.cpp).
  /// What a pass over the grains does after the pair forces (grain_pass).
  enum class Pass {
    totals,          ///< each grain's total force and torque, and the kinetic stress
    close,           ///< the same with the closing half kick first (the last step of an advance)
    close_and_open,  ///< close, then open the next step into `next` as drift() does
  };
  /// What opening a step from the current cell into `to` needs, alike for every grain.
  /// offset_wraps: the multiples of L by which `to` brought δ back into [−L/2, L/2) (the
  /// image counts' x gains offset_wraps × their y, docs/trajectory-format.md).
  struct Opening { double dt, half_dt, rate, scale, shift, jump, new_height; std::int64_t offset_wraps; };
  Opening opening(const Box& to) const;
  /// Opens a step for one grain whose velocity, ω and position at the end of the last step
  /// are v, w and r: the half kick, the affine dilation of the cell (and the mean shear flow
  /// with it), the drift and the Lees–Edwards wrap; writes its view.
  static void open_grain(const Opening& o, const Box& cell, Vec2 v, double w, Vec2 r,
                         double radius, Vec2 kick, double spin, GrainView& view, Vec2& displacement,
                         Image& image, Moves& largest);
  /// The image counts of grains [first, last) when δ wraps in the step `o` opens.
  void follow_offset_wrap(const Opening& o, std::size_t first, std::size_t last);
  /// Opening half kick and drift of grains [first, last) into `box`; returns their largest
  /// displacements. Opens the first step of an advance.
  Moves drift(std::size_t first, std::size_t last, const Box& box);
  /// One pass over the grains of blocks [block_begin, block_end): their totals (the block sums
  /// and the cross slots) and the kinetic stress with the full-step velocities, and what `pass`
  /// adds. `record`: keep the totals in the grains' force and torque.
  template <Pass pass>
  Moves grain_pass(std::size_t block_begin, std::size_t block_end, const Box& next, bool record);
  void finish_step();

  SimParameters m_parameters;
  ContactScales m_scales{};
  ContactLaw m_law;
  CellControl m_control;
  Grains m_grains;
  NeighbourList m_list;
  ForcePass m_forces;
  /// The threads' shares of the blocks at the end of the last advance (not state: the results
  /// do not depend on them).
  std::vector<std::size_t> m_share;

  // Written on every step (by one thread), read by all: on cache lines of their own, apart
  // from the array handles every phase reads, which would otherwise be fetched again from the
  // writer's core after each step.
  alignas(64) Box m_box{1.0, 1.0};
  std::int64_t m_step = 0;
  double m_time = 0.0;
  double m_strain = 0.0;
  double m_height_rate = 0.0;  ///< dH/dt of the last step
  double m_stress[4] = {0, 0, 0, 0};
  double m_contact_stress[4] = {0, 0, 0, 0};
  /// −∂σ_yy/∂(Ḣ/H) of the contact stress at the last step (ForcePass::rate_gain_sum / area).
  double m_rate_gain = 0.0;
  /// Kinetic σ_yy of the step before the last: the pressure control adds the kinetic part of
  /// the step before to the contact part of the last step.
  double m_kinetic_before = 0.0;
};

/// Random sequential deposition without contact at the initial solid fraction (largest grains
/// first), with the mean shear flow; mean mass 1. Throws ParameterError if it cannot be done.
Frame random_deposition(const SimParameters& parameters);

}  // namespace gs::sim
