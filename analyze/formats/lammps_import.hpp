// A LAMMPS run (a text dump, and optionally a dump local of its contacts) as a trajectory in
// reduced units, so that every analysis takes another engine's runs. The map from LAMMPS's
// columns and units to ours: docs/trajectory-format.md, "Importing a LAMMPS run".
#pragma once

#include <cmath>
#include <string>

namespace gs::analyze {

/// What to import and how to read it; NaN = not given.
struct LammpsImport {
  std::string input;            ///< the dump of the atoms
  std::string contacts;         ///< the dump local of the contacts (empty: frames only)
  std::string output;           ///< the trajectory to write (*.h5: archive; else a stream)
  std::string contact_columns;  ///< ROLE=COLUMN[+COLUMN...],... for the contact dump
  double pressure = NAN;        ///< imposed σ_yy, dump units (required)
  double shear_rate = NAN;      ///< imposed γ̇, dump units (required)
  double cohesion_number = 0.0;
  double density = NAN;   ///< mass per area when the dump has no mass column
  double timestep = NAN;  ///< time per step when the dump has no ITEM: TIME
  double diameter = NAN;  ///< unit of length (default: the first snapshot's mean diameter)
  double mass = NAN;      ///< unit of mass (default: the first snapshot's mean mass)
};

/// The dump's unit of length, mass and time per reduced unit (docs/notation.md): d, m and
/// √(m/P) (in 2D a pressure is a force per length).
struct ImportUnits {
  double length = NAN, mass = NAN, time = NAN;
};

struct ImportSummary {
  long snapshots = 0;
  std::size_t grains = 0;
  ImportUnits units;
  double inertial_number = NAN;           ///< the imposed γ̇ in reduced units
  double measured_inertial_number = NAN;  ///< the mean rate the tilt gives (NaN for one snapshot)
  /// The contact dump had the normal force only: tangential forces imported as 0, the run's
  /// /parameters import_tangential_force = absent.
  bool normal_only = false;
};

/// Reads the dumps and writes the trajectory (nothing under the output's name unless complete).
/// Throws UsageError for a bad option value, InputError naming the file, snapshot, step, line
/// and value for anything missing or inconsistent in the dumps.
ImportSummary import_lammps(const LammpsImport& import, const std::string& command_line);

}  // namespace gs::analyze
