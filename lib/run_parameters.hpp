// Run parameters of gs-sim (docs/model.md), in reduced units d = m = P = 1, described once in a
// table (run_parameter_table) from which the command-line options, the INI keys, the archive's
// /parameters, the checkpoint and the validation are all made.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "error.hpp"
#include "frame.hpp"

namespace gs {

/// The physics of a run (docs/model.md). Defaults follow the paper (Rognon et al.):
/// k_n/P = 1e4, e = 0.1, μ = 0.4, 20 % polydispersity; the cell and control defaults are
/// justified in docs/accuracy.md and docs/notation.md.
struct SimParameters {
  std::int64_t grains = 2000;
  double inertial_number = 0.1;    ///< I = γ̇ sqrt(m/P)
  double cohesion_number = 0.0;    ///< η = γ² / (2 k_n P)
  double strain = 20.0;            ///< total shear strain of the run
  std::uint64_t seed = 1;
  double stiffness = 1e4;          ///< k_n / P
  double stiffness_ratio = 0.5;    ///< k_t / k_n
  double friction = 0.4;           ///< Coulomb coefficient μ
  double restitution = 0.1;        ///< e of a binary collision, sets g_n per pair
  double diameter_min = 0.8;       ///< diameters uniform in [diameter_min, diameter_max] d
  double diameter_max = 1.2;
  double time_step = 0.02;         ///< dt / t_c, t_c the collision time of the lightest pair
  double pressure_damping = 50.0;  ///< g_P in sqrt(m P) units (dH/dt = (σ_yy − P) L / g_P)
  double aspect_ratio = 1.0;       ///< L / H of the cell at the target solid fraction 0.8
  double initial_solid_fraction = 0.45;  ///< of the random, contact-free start
  double skin = 0.3;               ///< Verlet skin, d
  /// Contact-law variants (ContactLaw): "elastic" limits friction by k_n h, "total" by the
  /// total normal force; dashpot_pull false clips k_n h + g_n dh/dt at 0.
  std::string coulomb_limit = "elastic";
  bool dashpot_pull = true;

  /// Throws ParameterError naming the first parameter out of its range and its value.
  void validate() const;
  /// Text form (the physics rows of the table), for the checkpoint.
  Parameters to_parameters() const;
  /// From a text form; keys of the output schedule and others are ignored. Throws InputError.
  static SimParameters from_parameters(const Parameters& p);
};

/// When a run writes what (in strain), apart from the physics.
struct OutputSchedule {
  double frame_every = 0.1;       ///< strain between configurations written (docs/accuracy.md: what persistence needs)
  double observe_every = 0.01;    ///< strain between observable samples
  double checkpoint_every = 1.0;  ///< strain between checkpoints (file output only)
};

struct RunParameters {
  SimParameters physics;
  OutputSchedule output;

  void validate() const;
  /// Text form of every row: the archive's /parameters and the journal header.
  Parameters to_parameters() const;
  /// Throws InputError naming the key and the value that do not parse or are missing.
  static RunParameters from_parameters(const Parameters& p);
};

/// One run parameter: its key (the archive's /parameters and the INI file; the command-line
/// flag is the key with '-' for '_'), its physical name, unit, rule and help.
struct ParameterRow {
  using Field = std::variant<std::int64_t SimParameters::*, std::uint64_t SimParameters::*,
                             double SimParameters::*, std::string SimParameters::*,
                             bool SimParameters::*, double OutputSchedule::*>;
  std::string_view key;
  char short_flag;         ///< 0 for none
  std::string_view name;   ///< what error messages call it
  std::string_view unit;
  std::string_view rule;   ///< the accepted values, as the error message states them
  std::string_view help;
  Field field;
  /// Whether a value is accepted (numbers; strings and switches are checked by their parser).
  bool (*accepts)(double value, const SimParameters& p);
  /// Archives written before the row existed lack it: its default applies.
  bool optional_in_archives = false;
};

/// The table: every run parameter once, in the order of the help text.
std::span<const ParameterRow> run_parameter_table();

/// The key of the table's row that holds `field` (&SimParameters::cohesion_number →
/// "cohesion_number"): the one spelling of a parameter's name. Throws std::logic_error for a
/// field without a row.
std::string_view key_of(ParameterRow::Field field);

/// The command-line flag of a parameter key ("time_step" → "time-step").
std::string flag_of(std::string_view key);
/// The value of a row in its text form (as /parameters stores it).
std::string text_of(const ParameterRow& row, const RunParameters& run);
/// Sets a row from its text form; throws ParameterError naming the row and the text.
void set_from_text(const ParameterRow& row, RunParameters& run, const std::string& text);

/// Derived contact constants shared by the simulator, its tests and the benchmarks.
struct ContactScales {
  double shear_rate;       ///< γ̇ = I sqrt(P/m)
  double surface_energy;   ///< γ = sqrt(2 k_n P η)
  double damping_ratio;    ///< ζ = −ln e / sqrt(π² + ln² e)
  double collision_time;   ///< t_c of the lightest pair (smallest reduced mass)
  double stability_limit;  ///< largest stable dt: 2 / ω_max (normal or tangential mode)
  double dt;
};

/// ζ = −ln e / sqrt(π² + ln² e): the damping ratio of the linear spring-dashpot whose binary
/// collision has restitution e (docs/model.md).
double damping_ratio(double restitution);

/// Scales of a run whose lightest pair has reduced mass `lightest_pair_mass`.
ContactScales contact_scales(const SimParameters& p, double lightest_pair_mass);

}  // namespace gs
