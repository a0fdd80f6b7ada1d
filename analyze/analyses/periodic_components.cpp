#include "periodic_components.hpp"

#include "error.hpp"

namespace gs::analyze {

PeriodicComponents::PeriodicComponents(std::size_t nodes) : m_parent(nodes), m_offset(nodes) {
  for (std::size_t k = 0; k < nodes; ++k) m_parent[k] = static_cast<std::uint32_t>(k);
}

std::uint32_t PeriodicComponents::find(std::uint32_t i, ImageShift& offset) {
  // Two passes: find the root and the offset of i, then point every node of the path at the
  // root with its own offset.
  std::uint32_t root = i;
  ImageShift total{};
  while (m_parent[root] != root) {
    total = total + m_offset[root];
    root = m_parent[root];
  }
  offset = total;
  ImageShift remaining = total;
  for (std::uint32_t k = i; m_parent[k] != k;) {
    const std::uint32_t next = m_parent[k];
    const ImageShift own = m_offset[k];
    m_parent[k] = root;
    m_offset[k] = remaining;
    remaining = remaining - own;
    k = next;
  }
  return root;
}

void PeriodicComponents::bond(std::uint32_t i, std::uint32_t j, ImageShift t) {
  if (i >= m_parent.size() || j >= m_parent.size())
    throw InputError("bond between nodes " + std::to_string(i) + " and " + std::to_string(j) +
                     " of a network of " + std::to_string(m_parent.size()));
  ImageShift oi, oj;
  const std::uint32_t ri = find(i, oi), rj = find(j, oj);
  // The bonded copy of j sits at (position of i) + t: in ri's unwrapped frame, oi + t.
  const ImageShift w = oi + t - oj;
  if (ri != rj) {
    m_parent[rj] = ri;
    m_offset[rj] = w;
  } else if (!(w == ImageShift{})) {
    m_wraps.push_back({i, w});
  }
}

void PeriodicComponents::finish() {
  const std::size_t n = m_parent.size();
  m_labels.assign(n, 0);
  m_components.clear();
  std::vector<std::uint32_t> label_of_root(n, UINT32_MAX);
  ImageShift unused;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t root = find(k, unused);
    if (label_of_root[root] == UINT32_MAX) {
      label_of_root[root] = static_cast<std::uint32_t>(m_components.size());
      m_components.emplace_back();
    }
    m_labels[k] = label_of_root[root];
    ++m_components[m_labels[k]].size;
  }
  // The rank of each component's wrap lattice: a first translation, then any not parallel.
  std::vector<ImageShift> first(m_components.size());
  for (const Wrap& wrap : m_wraps) {
    Component& c = m_components[m_labels[wrap.node]];
    ImageShift& w1 = first[m_labels[wrap.node]];
    const ImageShift w = wrap.w;
    if (w.row != 0) c.spans_y = true;
    if (c.wrap_rank == 0) {
      c.wrap_rank = 1;
      w1 = w;
    } else if (c.wrap_rank == 1 &&
               static_cast<long>(w1.col) * w.row - static_cast<long>(w1.row) * w.col != 0) {
      c.wrap_rank = 2;
    }
  }
  for (std::size_t c = 0; c < m_components.size(); ++c) {
    Component& comp = m_components[c];
    comp.spans_x = comp.wrap_rank == 2 || (comp.wrap_rank == 1 && first[c].row == 0);
    comp.spans_y = comp.spans_y || comp.wrap_rank == 2;
  }
}

}  // namespace gs::analyze
