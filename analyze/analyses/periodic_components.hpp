// Connected components of a bond network in a Lees–Edwards cell, and how each wraps the cell.
#pragma once

#include <cstdint>
#include <vector>

#include "box.hpp"

namespace gs::analyze {

/// Union–find over the nodes (grains or power cells) of one frame, whose bonds join a node to
/// an image of another: bond(i, j, t) says that i touches the copy of j translated by the
/// lattice vector t (Box::minimum_image_shift, Box::shift_between). Each node carries its
/// lattice offset from its component's root, so following bonds unwraps a component exactly,
/// whatever the Lees–Edwards shift δ of the frame. A bond that closes a loop with a net
/// translation w ≠ 0 means the component touches its own image at w: it is infinite in the
/// periodic tiling. The translations w of a component span a sublattice of rank 0 (a finite
/// cluster), 1 (a strip along one lattice direction) or 2 (a network spanning the plane).
///
/// * spans_y: some w has a b-component (row ≠ 0): the component connects the bottom of the
///   cell to the top, through the sheared image above.
/// * spans_x: the sublattice holds a multiple of a (rank 2, or rank 1 along a): the component
///   connects the left side of the cell to the right, a layer along the flow.
class PeriodicComponents {
 public:
  struct Component {
    std::uint32_t size = 0;  ///< nodes
    int wrap_rank = 0;       ///< 0, 1 or 2 (see above)
    bool spans_x = false;
    bool spans_y = false;
  };

  explicit PeriodicComponents(std::size_t nodes);

  /// i touches the image of j translated by t. Bonds may come in any order and more than once.
  void bond(std::uint32_t i, std::uint32_t j, ImageShift t);
  /// Labels the components 0, 1, … in order of their smallest node. Call once, after the bonds.
  void finish();

  std::size_t count() const { return m_components.size(); }
  /// Component of each node (after finish()).
  const std::vector<std::uint32_t>& labels() const { return m_labels; }
  const std::vector<Component>& components() const { return m_components; }

 private:
  /// Root of i, and i's offset from it (path compression keeps the offsets).
  std::uint32_t find(std::uint32_t i, ImageShift& offset);

  std::vector<std::uint32_t> m_parent;
  std::vector<ImageShift> m_offset;  ///< node's position relative to its parent, lattice units
  struct Wrap {
    std::uint32_t node;
    ImageShift w;
  };
  std::vector<Wrap> m_wraps;
  std::vector<std::uint32_t> m_labels;
  std::vector<Component> m_components;
};

}  // namespace gs::analyze
