// The gs-sim engine: polydisperse disks in a Lees–Edwards cell at imposed pressure and shear
// rate (docs/model.md), integrated with velocity Verlet.
#pragma once

#include <array>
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
  Divergence(std::int64_t at, const std::string& what)
      : std::runtime_error("diverged at step " + std::to_string(at) + ": " + what), step(at) {}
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
  /// Advances `steps` time steps in one parallel region (the threads of OpenMP), as `steps`
  /// calls of step() would, bit for bit. Throws Divergence, with the state of the failed step.
  void advance(std::int64_t steps);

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

  // Read access for tests and benchmarks, in the grains' original order (frame order).
  std::vector<Vec2> positions() const { return original_order(m_position); }
  std::vector<Vec2> velocities() const { return original_order(m_velocity); }
  std::vector<Vec2> forces() const { return original_order(m_force); }
  std::vector<double> radii() const { return original_order(m_radius); }
  std::vector<double> masses() const { return original_order(m_mass); }
  /// Neighbour pairs (i < j, original indices, sorted) currently in the Verlet list.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbour_pairs() const;
  /// All pairs closer than r_i + r_j + skin, by brute force over every pair and image
  /// (original indices).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs() const;
  std::size_t rebuild_count() const { return m_rebuilds; }

 private:
  Simulation() = default;
  void initialise_derived();
  void random_start();
  template <class T>
  std::vector<T> original_order(const std::vector<T>& internal) const {
    std::vector<T> out(internal.size());
    for (std::size_t k = 0; k < internal.size(); ++k) out[m_original[k]] = internal[k];
    return out;
  }
  /// Reorders every per-grain array so that grains sharing a cell are neighbours in memory.
  void sort_spatially(const std::vector<std::uint32_t>& order);
  void rebuild_pairs();
  /// The three parts of rebuild_pairs: checks, old springs, cells and the spatial sort (one
  /// thread); the candidate search of chunks [first_chunk, last_chunk) (any thread); the new
  /// list (one thread).
  void rebuild_begin();
  void rebuild_search(std::size_t first_chunk, std::size_t last_chunk);
  void rebuild_end();
  /// Key of a pair by the grains' original indices (stable across the spatial sort).
  std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) const;
  /// Orders the list (blocks, gaps) and derives the pair constants, the output forces and the
  /// block and cross-slot bookkeeping from the pairs' i, j, spring and overlap.
  void finish_pairs();
  /// Number of fixed grain blocks of the force loop.
  std::size_t blocks() const;
  /// Pair forces of the pairs whose i lies in blocks [block_begin, block_end), added to the
  /// block sums; sets `diverged` on a non-finite force or an overlap beyond half a radius.
  /// `record`: also keep each contact's f_n and f_t for the output (m_pair_force), which only
  /// the last step before a frame needs.
  void pair_forces(std::size_t block_begin, std::size_t block_end, bool& diverged, bool record);
  /// Throws Divergence naming the first pair that went wrong.
  void check_divergence() const;
  /// Component c (xx, xy, yx, yy) of the blocks' pair stress sums, in block order, not yet
  /// divided by the area.
  double contact_sum(int c) const;
  /// Stress (total and contact part) from the block sums, in block order, in a cell of `area`.
  void sum_stress(double* total, double* contact, double area) const;
  /// The pair forces, the grains' totals and the stress, on one thread (the start of a run).
  void compute_forces();
  /// The cell after the pressure control of one step.
  Box next_box(double stress_yy, std::int64_t step, double& height_rate) const;
  /// Largest squared displacements apart from the mean flow, since the last rebuild and in
  /// this step.
  struct Moves { double since_rebuild2, step2; };
  /// Opening half kick, affine dilation, drift and Lees–Edwards wrap of grains [first, last)
  /// into `box`; returns their largest displacements. Opens the first step of an advance.
  Moves drift(std::size_t first, std::size_t last, const Box& box);
  /// Adopts the new cell and advances the clock of the pair checks; returns whether the
  /// Verlet list must be rebuilt.
  bool commit_drift(const Box& box, double height_rate, const Moves& moves);
  /// What a pass over the grains does after the pair forces (grain_pass).
  enum class Pass {
    totals,          ///< each grain's total force and torque, and the kinetic stress
    close,           ///< the same with the closing half kick first (the last step of an advance)
    close_and_open,  ///< close, then open the next step into `next` as drift() does
  };
  /// One pass over the grains of blocks [block_begin, block_end): their totals (the block
  /// sums and the cross slots) and the kinetic stress with the full-step velocities, and what
  /// `pass` adds. Returns the largest displacements of an opened step. `record`: keep the
  /// totals in m_force / m_torque (only the drift of the next advance and the output read them).
  template <Pass pass>
  Moves grain_pass(std::size_t block_begin, std::size_t block_end, const Box& next, bool record);
  /// What opening a step from the current cell into `to` needs, alike for every grain (apart
  /// from the cell itself, whose address the rare wrap passes on: the scalars stay in
  /// registers only in a struct of their own).
  struct Opening { double dt, half_dt, rate, scale, shift, jump, new_height; };
  Opening opening(const Box& to) const;
  struct GrainView;
  /// Opens a step for one grain whose velocity, ω and position at the end of the last step
  /// are v, w and r: the half kick (changes `kick` and `spin` of velocity and ω), the affine
  /// dilation of the cell (and the mean shear flow with it), the drift and the Lees–Edwards
  /// wrap; writes its view.
  static void open_grain(const Opening& o, const Box& cell, Vec2 v, double w, Vec2 r,
                         double radius, Vec2 kick, double spin, GrainView& view, Vec2& peculiar,
                         Moves& largest);
  void finish_step();
  /// Grains per block of the force loop. Blocks are fixed (not per thread), so every sum is
  /// taken in the same order on any number of threads.
  static constexpr std::size_t grain_block = 128;

  SimParameters m_parameters;
  ContactScales m_scales{};
  ContactLaw m_law{};
  bool m_pressure_control = true;

  // Per-grain arrays in internal (spatially sorted) order; m_original maps back.
  std::vector<Vec2> m_position, m_velocity, m_force;
  std::vector<double> m_omega, m_torque, m_radius, m_mass;
  /// What the drift and the totals read of a grain's mass, in one place: one stream instead of
  /// three.
  struct Inertia { double inverse_mass, inverse_inertia, mass; };
  std::vector<Inertia> m_inertia;
  std::vector<std::int64_t> m_id;
  std::vector<std::uint32_t> m_original;

  // Verlet list: pairs i < j, by i then j (so grouped by the grain block of i), with their
  // tangential spring. 32 bytes, what the first pass of the pair loop streams through.
  struct Pair {
    std::uint32_t i = 0, j = 0;
    std::uint32_t slot = 0;   ///< where its force goes for j: a cross slot, or a spare one
    float gap = 0.0f;         ///< gap at the rebuild, rounded down (its first check threshold);
                              ///< −1 if it touched just before
    double xi = 0.0;          ///< accumulated tangential displacement (the spring)
    double h = 0.0;           ///< overlap at the last evaluation (> 0: in contact)
  };
  std::vector<Pair> m_pairs;
  /// Normal and tangential force of each contact at the last recorded evaluation (the last
  /// step of every advance; meaningful for the pairs touching then, h > 0).
  struct PairForce { double fn = 0.0, ft = 0.0; };
  std::vector<PairForce> m_pair_force;
  std::vector<PairConstants> m_pair_constants;
  // What the pair loop reads of a grain, in one cache line; written by the drift. During a
  // run (advance) it is also the home of the grain's position, velocity and ω, which the drift
  // and the totals update here (sync_from_views copies them back).
  struct alignas(64) GrainView {
    Vec2 position{};
    Vec2 velocity{};      ///< at t + dt/2 in the pair loop (velocity Verlet), t + dt after totals
    Vec2 velocity_end{};  ///< predicted at t + dt with the last forces
    double omega = 0.0;   ///< ω (the pair loop takes ω r, the same product as before)
    double radius = 0.0;
  };
  std::vector<GrainView> m_view;
  /// Refreshes m_view[k] from the per-grain arrays.
  void refresh_view(std::size_t k);
  /// During a run (advance) the drift and the totals keep each grain's position, velocity and
  /// ω in its view only, one line instead of four; this copies them back to m_position,
  /// m_velocity and m_omega, for the rebuilds and at the end of a run.
  void sync_from_views();
  /// A fixed block's stress sum, on a cache line of its own (written by its thread).
  struct alignas(64) Partial { std::array<double, 4> sum; };
  std::vector<Partial> m_partial;
  // The pairs of block b are m_block_pair[b] .. m_block_pair[b + 1]. A pair whose j lies in a
  // later block gives its force to j through a cross slot: the pair loop writes the force
  // there, and the grain loop adds the slots listed (CSR) in m_cross_offset / m_cross_slots.
  std::vector<std::uint32_t> m_block_pair, m_cross_offset, m_cross_slots;
  /// A pair p needs its distance checked only once m_clock ≥ m_due[p]; until then it is
  /// known to be apart.
  std::vector<double> m_due;
  /// First cross slot of each block's pairs (they are numbered in pair order); the slots
  /// after the last are the blocks' spare ones.
  std::vector<std::uint32_t> m_block_slot;
  // What a block's pairs read from, and its grains receive from, other blocks (CSR by block,
  // ascending): the grains j in later blocks (m_block_far) and the cross slots of the pairs
  // from earlier blocks (m_block_inbound). Only for fetching ahead: a thread loads the lines
  // that another thread wrote in this step before it needs them.
  std::vector<std::uint32_t> m_far_offset, m_block_far, m_inbound_offset, m_block_inbound;
  /// Loads (a byte of each) the views of the grains beyond block `end` that blocks
  /// [begin, end) pair with.
  void fetch_far_views(std::size_t begin, std::size_t end) const;
  /// Loads the cross slots written by blocks before `begin` for blocks [begin, end).
  void fetch_inbound(std::size_t begin, std::size_t end) const;
  /// A force and its Σ f_t: of a pair in a cross slot, or summed on a grain within its block.
  struct Sum { Vec2 force; double ft; };
  std::vector<Sum> m_cross;
  /// Per grain, the sum within its block (one spare sum per block at the end, for the
  /// contributions that go to another block).
  std::vector<Sum> m_sum;
  /// Work of a rebuild between its parts.
  struct Rebuild {
    struct History { std::uint64_t key; double xi, h; };
    std::vector<History> history;  ///< springs of the old list, sorted by key
    std::vector<std::uint32_t> cell_start, cell_of;
    int nx = 0, ny = 0;
    double wx = 0.0;
    std::size_t chunks = 0;
    std::vector<std::vector<Pair>> found;  ///< the new pairs of each chunk
  };
  Rebuild m_rebuild;
  /// The threads' shares of the blocks at the end of the last advance (not state: the results
  /// do not depend on them).
  std::vector<std::size_t> m_share;
  // Rebuild bookkeeping.
  std::vector<Vec2> m_peculiar;        ///< displacement apart from the mean flow since the rebuild
  double m_reference_height = 1.0;     ///< H at the last rebuild
  double m_reach = 1.0;                ///< d_max + skin
  std::size_t m_rebuilds = 0;

  // Written on every step (by one thread), read by all: on cache lines of their own, apart
  // from the array handles every phase reads, which would otherwise be fetched again from the
  // writer's core after each step.
  alignas(64) Box m_box{1.0, 1.0};
  std::int64_t m_step = 0;
  double m_time = 0.0;
  double m_strain = 0.0;
  double m_height_rate = 0.0;  ///< dH/dt of the last step
  /// The clock of the pair checks: a bound on how much closer any two grains can have come
  /// since the last rebuild, summed step by step (commit_drift).
  double m_clock = 0.0;
  double m_strain_since_rebuild = 0.0;  ///< shear strain since the last rebuild
  double m_peculiar_max = 0.0;          ///< largest |peculiar displacement| since the rebuild
  double m_stress[4] = {0, 0, 0, 0};
  double m_contact_stress[4] = {0, 0, 0, 0};
  /// Kinetic σ_yy of the step before the last: the pressure control adds the kinetic part of
  /// the step before to the contact part of the last step (advance).
  double m_kinetic_before = 0.0;
};

}  // namespace gs::sim
