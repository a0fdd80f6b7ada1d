// The force pass: the contact law over the Verlet list, in fixed blocks of grains, each force
// summed on both grains without atomics (docs/performance.md, "How the engine is built").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "box.hpp"
#include "contact_law.hpp"
#include "grains.hpp"
#include "neighbour_list.hpp"

namespace gs::sim {

/// What the force pass needs of the cell's motion in this step.
struct CellMotion {
  Box box;
  double shear_rate;   ///< γ̇
  double height_rate;  ///< dH/dt of the step
  double dt;
};

class ForcePass {
 public:
  /// A force and its Σ f_t: of a pair in a cross slot, or summed on a grain within its block.
  struct Sum {
    Vec2 force;
    double ft;
  };
  /// A fixed block's stress sum (xx, xy, yx, yy) and, for the contact part, the stress's
  /// response to the cell's dilation rate (rate_gain), on a cache line of its own (written by
  /// its thread).
  struct alignas(64) Partial {
    std::array<double, 5> sum;
  };
  /// Normal and tangential force of a contact at the last recorded evaluation.
  struct PairForce {
    double fn = 0.0, ft = 0.0;
  };

  /// Sizes the sums for a newly built list of `grains` grains; forgets the recorded forces.
  void resize(const NeighbourList& list, std::size_t grains);

  /// Pair forces of the pairs whose i lies in blocks [block_begin, block_end), added to the
  /// per-grain block sums and cross slots, and the blocks' contact stress sums. Sets `diverged`
  /// on a non-finite force or an overlap beyond half a radius. `record`: also keep each
  /// contact's f_n and f_t for the output, which only the last step before a frame needs.
  void run(NeighbourList& list, const GrainView* view, const ContactLaw::Kernel& law,
           const CellMotion& motion, std::size_t block_begin, std::size_t block_end, bool& diverged,
           bool record);
  /// Throws Divergence (at `step`) naming the first pair that went wrong.
  void check_divergence(const NeighbourList& list, const Grains& grains, std::int64_t step) const;

  /// Loads the cross slots written by blocks before `begin` for blocks [begin, end): the grain
  /// pass reads them next.
  void fetch_inbound(const NeighbourList& list, std::size_t begin, std::size_t end) const;

  /// Component c (xx, xy, yx, yy; 4: the rate gain) of the blocks' contact sums, in block order, not yet
  /// divided by the area.
  double contact_sum(int c) const;
  /// Stress (total and contact part) from the block sums (contact, then kinetic), in block
  /// order, in a cell of `area`.
  void sum_stress(double* total, double* contact, double area) const;
  /// −∂σ_yy/∂(Ḣ/H) of the contact stress at fixed positions and velocities, not yet divided by
  /// the area: Σ ∂f_n/∂(dh/dt) (n_y r_y)² over the contacts, in block order (the dashpots'
  /// instantaneous response to the cell's rate, which the pressure control must account for:
  /// docs/model.md, "Pressure control").
  double rate_gain_sum() const { return contact_sum(4); }

  /// Per grain, the sum within its block (then one spare sum per block, for the contributions
  /// that go to another block).
  std::vector<Sum> sum;
  /// Forces of the pairs that cross blocks, in their slots (then the blocks' spare slots).
  std::vector<Sum> cross;
  /// The blocks' contact stress sums, then their kinetic ones (written by the grain pass).
  std::vector<Partial> partial;
  /// Forces of the listed pairs at the last recorded evaluation (meaningful where h > 0).
  std::vector<PairForce> pair_force;

 private:
  std::size_t m_grains = 0, m_blocks = 0;
};

}  // namespace gs::sim
