// The Verlet list of a run: pairs closer than r_i + r_j + skin, in fixed blocks of grains, with
// the bookkeeping that lets two threads sum forces without atomics and skip pairs known to be
// apart (docs/performance.md, "How the engine is built").
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "box.hpp"
#include "grains.hpp"

namespace gs::sim {

/// A listed pair i < j (internal indices) with its tangential spring. 32 bytes: what the first
/// pass of the pair loop streams through.
struct Pair {
  std::uint32_t i = 0, j = 0;
  std::uint32_t slot = 0;  ///< where its force goes for j: a cross slot, or a block's spare one
  float gap = 0.0f;        ///< gap at the rebuild, rounded down (its first check threshold);
                           ///< −1 if it touched just before
  double xi = 0.0;         ///< accumulated tangential displacement (the spring)
  double h = 0.0;          ///< overlap at the last evaluation (> 0: in contact)
};

/// Largest squared displacements apart from the mean flow, since the last rebuild and in one
/// step.
struct Moves {
  double since_rebuild2, step2;
};

class NeighbourList {
 public:
  /// Grains per block of the force pass. Blocks are fixed (not per thread), so every sum is
  /// taken in the same order on any number of threads.
  static constexpr std::size_t grain_block = 128;
  /// The blocks' spare sums (24 bytes each) lie this many apart, so that what one thread
  /// writes on every step shares no cache line with another thread's (nor the first spare with
  /// the last grain's sum).
  static constexpr std::size_t spare_stride = 4;

  NeighbourList() = default;
  /// reach = d_max + skin: the largest distance of a listed pair.
  NeighbourList(double skin, double reach) : m_skin(skin), m_reach(reach) {}

  double reach() const { return m_reach; }
  double skin() const { return m_skin; }
  std::size_t rebuilds() const { return m_rebuilds; }
  static std::size_t blocks(std::size_t grains) { return (grains + grain_block - 1) / grain_block; }

  /// A rebuild in three parts: the checks, the old springs, the cells and the spatial sort of
  /// `grains` (one thread; throws Divergence at `step` if the cell became too small); the
  /// candidate search of chunks [first, last) (any thread); the new list (one thread).
  void begin_rebuild(Grains& grains, const Box& box, std::int64_t step, double dt);
  void search(const Grains& grains, const Box& box, std::size_t first, std::size_t last);
  void end_rebuild(const Grains& grains, const Box& box);
  std::size_t search_chunks() const { return m_work.chunks; }
  void rebuild(Grains& grains, const Box& box, std::int64_t step, double dt) {
    begin_rebuild(grains, box, step, dt);
    search(grains, box, 0, search_chunks());
    end_rebuild(grains, box);
  }

  /// Takes a saved list (a checkpoint's) as if just rebuilt; throws std::invalid_argument
  /// unless it is grouped by the block of i with i < j < grains.size().
  void restore(std::vector<Pair> pairs, const Grains& grains, const Box& box);
  /// After a restore: the rebuild bookkeeping of the interrupted run, so that the next rebuild
  /// comes at the same step. Every pair is due for a distance check at the next step.
  void restore_bookkeeping(std::vector<Vec2> displacement, double reference_height,
                           double strain_since_rebuild, double displacement_max);

  /// The clock of the pair checks and the skin criterion after a drift from `from` to `to`
  /// with the grains' largest displacements `moves`, at shear rate γ̇ and step dt. Returns
  /// whether the list must be rebuilt before the next force pass.
  bool after_drift(const Box& from, const Box& to, const Moves& moves, double shear_rate, double dt);

  /// Pairs (i < j, original indices, sorted).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> original_pairs(const Grains& grains) const;

  // The list and its block layout, read and written by the force pass.
  std::vector<Pair> pairs;
  /// Pairs of block b: block_pair[b] .. block_pair[b + 1]. A pair whose j lies in a later block
  /// gives its force to j through a cross slot: the force pass writes it there, and the grain
  /// pass adds the slots listed (CSR) in cross_offset / cross_slots.
  std::vector<std::uint32_t> block_pair, cross_offset, cross_slots;
  /// First cross slot of each block's pairs (numbered in pair order); after the last come the
  /// blocks' spare slots.
  std::vector<std::uint32_t> block_slot;
  /// Per block (CSR, ascending): the grains j in later blocks its pairs read (block_far) and
  /// the cross slots of pairs from earlier blocks its grains receive (block_inbound). Only for
  /// fetching ahead the lines another thread wrote in this step.
  std::vector<std::uint32_t> far_offset, block_far, inbound_offset, block_inbound;
  /// A pair p needs its distance checked only once clock ≥ due[p]; until then it is apart.
  std::vector<double> due;
  /// Each grain's displacement apart from the mean flow since the rebuild (the drift adds it).
  std::vector<Vec2> displacement;

  double reference_height() const { return m_reference_height; }
  double strain_since_rebuild() const { return m_strain_since_rebuild; }
  double displacement_max() const { return m_displacement_max; }
  double clock() const { return m_clock; }

 private:
  /// Orders the list's block and cross-slot bookkeeping from the pairs' i and j.
  void finish(std::size_t grains, double height);
  std::uint64_t pair_key(const Grains& grains, std::uint32_t a, std::uint32_t b) const;

  /// Work of a rebuild between its parts.
  struct Work {
    struct History {
      std::uint64_t key;
      double xi, h;
    };
    std::vector<History> history;  ///< springs of the old list, sorted by key
    std::vector<std::uint32_t> cell_start, cell_of;
    int nx = 0, ny = 0;
    double wx = 0.0;
    std::size_t chunks = 0;
    std::vector<std::vector<Pair>> found;  ///< the new pairs of each chunk
  };
  Work m_work;
  double m_skin = 0.3, m_reach = 1.5;
  double m_reference_height = 1.0;  ///< H at the last rebuild
  std::size_t m_rebuilds = 0;
  // Written on every step by one thread and read by all: a cache line of their own, apart from
  // the array handles that every phase reads.
  alignas(64) double m_clock = 0.0;  ///< bound on how much closer any two grains came since the rebuild
  double m_strain_since_rebuild = 0.0;
  double m_displacement_max = 0.0;  ///< largest |displacement| since the rebuild
};

}  // namespace gs::sim
