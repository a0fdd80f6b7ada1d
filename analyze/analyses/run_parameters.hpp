// What the analyses read off a run's /parameters (docs/trajectory-format.md): numbers, the
// shear rate, and whether the tangential contact force was recorded.
#pragma once

#include <string>

#include "frame.hpp"

namespace gs::analyze {

/// The value of a numeric run parameter, or fallback when it is absent or not a number.
double numeric_parameter(const Parameters& p, const std::string& key, double fallback);

/// Whether the run was imported from a contact dump with the normal force only (its
/// /parameters say import_tangential_force = absent): σ_xy and μ* cannot be had from it.
bool tangential_forces_absent(const Parameters& p);

/// γ̇ of a run in reduced units (docs/notation.md: γ̇ = I sqrt(P/m) with m = P = 1), from its
/// /parameters; NaN when they do not give it.
double shear_rate_of(const Parameters& p);

}  // namespace gs::analyze
