// The archive schema: the one table that drives the HDF5 writer, the reader's checks and
// docs/trajectory-format.md (a test compares that document with this table).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace gs::schema {

enum class Type { int64, float64, uint32 };

/// Which clock a dataset's leading dimension runs on: frames F, observables O, contacts C
/// (the CSR rows of all frames), or none (time-independent, [N]).
enum class Series { frame, observable, contact, fixed };

struct Dataset {
  std::string_view path;
  Type type;
  std::string_view shape;  ///< symbolic: F frames, N grains, O observable samples, C contacts
  std::string_view units;
  Series series;
  std::string_view meaning;
  bool optional = false;  ///< present only when the frames carry it
};

inline constexpr std::string_view particles = "/particles/disks";
/// Clocks: step and time of every other element of the same series are hard links to these.
inline constexpr std::string_view frame_clock = "/particles/disks/position";
inline constexpr std::string_view observable_clock = "/observables/pressure";

// clang-format off
inline constexpr std::array<Dataset, 27> datasets{{
  {"/particles/disks/position/step",  Type::int64,   "[F]",       "1",         Series::frame, "step of each frame; the frame clock"},
  {"/particles/disks/position/time",  Type::float64, "[F]",       "sqrt(m/P)", Series::frame, "time of each frame"},
  {"/particles/disks/position/value", Type::float64, "[F][N][2]", "d",         Series::frame, "centre, in the primary cell [0,L) x [0,H)"},
  {"/particles/disks/velocity/value", Type::float64, "[F][N][2]", "d sqrt(P/m)", Series::frame, "velocity, laboratory frame (includes the mean shear flow)"},
  {"/particles/disks/angular_velocity/value", Type::float64, "[F][N]", "sqrt(P/m)", Series::frame, "angular velocity, counter-clockwise positive"},
  {"/particles/disks/box/edges/value", Type::float64, "[F][2][2]", "d",        Series::frame, "rows: a = (L, 0), b = (delta, H)"},
  {"/particles/disks/box/lees_edwards_offset/value", Type::float64, "[F]", "d", Series::frame, "delta in [-L/2, L/2)"},
  {"/particles/disks/box/strain/value", Type::float64, "[F]",      "1",         Series::frame, "cumulative shear strain"},
  {"/particles/disks/local_solid_fraction/value", Type::float64, "[F][N]", "1", Series::frame, "nu_i of the radical tessellation (tessellated runs only)", true},
  {"/particles/disks/image/value",    Type::int64,   "[F][N][2]", "1",         Series::frame, "image counts: unwrapped centre = position + x a + y b", true},
  {"/particles/disks/radius",         Type::float64, "[N]",       "d",         Series::fixed, "radius"},
  {"/particles/disks/mass",           Type::float64, "[N]",       "m",         Series::fixed, "mass"},
  {"/particles/disks/id",             Type::int64,   "[N]",       "1",         Series::fixed, "grain identifier"},
  {"/contacts/offset",                Type::int64,   "[F+1]",     "1",         Series::frame, "contacts of frame f are rows offset[f] .. offset[f+1]-1"},
  {"/contacts/pair",                  Type::uint32,  "[C][2]",    "1",         Series::contact, "indices i < j of the touching grains"},
  {"/contacts/normal_force",          Type::float64, "[C]",       "P d",       Series::contact, "f_n, positive = repulsive, cohesion included"},
  {"/contacts/tangential_force",      Type::float64, "[C]",       "P d",       Series::contact, "force on j from i along t = perp(n)"},
  {"/contacts/overlap",               Type::float64, "[C]",       "d",         Series::contact, "h = r_i + r_j - |r_ij|"},
  {"/observables/pressure/step",      Type::int64,   "[O]",       "1",         Series::observable, "step of each sample; the observable clock"},
  {"/observables/pressure/time",      Type::float64, "[O]",       "sqrt(m/P)", Series::observable, "time of each sample"},
  {"/observables/pressure/value",     Type::float64, "[O]",       "P",         Series::observable, "sigma_yy"},
  {"/observables/stress/value",       Type::float64, "[O][2][2]", "P",         Series::observable, "sigma, rows (xx, xy), (yx, yy)"},
  {"/observables/solid_fraction/value", Type::float64, "[O]",     "1",         Series::observable, "nu = sum of grain areas / (L H)"},
  {"/observables/height/value",       Type::float64, "[O]",       "d",         Series::observable, "cell height H"},
  {"/observables/strain/value",       Type::float64, "[O]",       "1",         Series::observable, "cumulative shear strain"},
  {"/observables/coordination/value", Type::float64, "[O]",       "1",         Series::observable, "z = 2 contacts / N"},
  {"/observables/kinetic_energy/value", Type::float64, "[O]",     "P d^2",     Series::observable, "sum of m dv^2 / 2 about the mean shear profile"},
}};
// clang-format on

inline constexpr std::string_view type_name(Type t) {
  switch (t) {
    case Type::int64: return "int64";
    case Type::float64: return "float64";
    case Type::uint32: return "uint32";
  }
  return "?";
}

/// Looks a dataset up by path; the table is small, a linear scan is clearer than a map.
const Dataset& find(std::string_view path);

/// The H5MD 1.1 unit string of a dataset's units (the units module's grammar: unit symbols,
/// each with an optional non-zero integer power, separated by spaces) in the reduced system
/// d (mean grain diameter), m (mean grain mass), t = sqrt(m/P) (P the imposed pressure, a force
/// per length in 2D, so P = m t-2); empty for a dimensionless quantity ("1"). Throws
/// std::logic_error for units the table does not know.
std::string_view h5md_unit(std::string_view units);
/// The units module's `system` attribute: what d, m and t are.
inline constexpr std::string_view unit_system =
    "granshear reduced units: d = mean grain diameter, m = mean grain mass, t = sqrt(m/P) with P the imposed "
    "pressure (force per length); P = m t-2";

}  // namespace gs::schema
