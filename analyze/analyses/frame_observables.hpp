// The observables of one frame recomputed from its grains and contacts, for trajectories that
// come without them (imported from another engine).
#pragma once

#include <array>

#include "frame.hpp"

namespace gs::analyze {

/// σ = (1/(L H)) [Σ_contacts f ⊗ r_ij + Σ_grains m δv ⊗ δv] (docs/notation.md, "Signs"), with f
/// the force on j from i (f_n n + f_t t), r_ij the minimum image of r_j − r_i and δv the velocity
/// about the mean flow v_x = γ̇ (y − H/2); P = σ_yy, ν = Σ π r_i² / (L H), z = 2 contacts / N and
/// E_k = Σ m δv² / 2: what gs-sim writes for the same frame (tests/test_import.cpp).
Observables frame_observables(const Frame& frame, double shear_rate);

/// Σ_grains m δv ⊗ δv (row-major xx, xy, yx, yy), not divided by the area: the kinetic part of
/// the stress of frame_observables, δv about the mean flow v_x = γ̇ (y − H/2).
std::array<double, 4> kinetic_stress_sum(const Frame& frame, double shear_rate);

}  // namespace gs::analyze
