// Extended XYZ, as ASE reads it (ase.io.read), for the frames of a run (docs/trajectory-format.md,
// "Exports").
#pragma once

#include <ostream>

#include "frame.hpp"

namespace gs::analyze {

/// One frame as extended XYZ in ASE's names: species X (ASE's dummy element: a grain is no
/// element), masses and momenta (get_velocities() divides the one by the other), radius, the
/// local solid fraction when tessellated; the cell's third vector is a unit z, not periodic.
void write_xyz(std::ostream& out, const Frame& frame);

}  // namespace gs::analyze
