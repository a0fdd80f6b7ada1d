#include "run_parameters.hpp"

#include <array>
#include <charconv>
#include <cerrno>
#include <stdexcept>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <type_traits>

namespace gs {

namespace {

bool positive(double v, const SimParameters&) { return v > 0 && std::isfinite(v); }
bool non_negative(double v, const SimParameters&) { return v >= 0 && std::isfinite(v); }
bool anything(double, const SimParameters&) { return true; }

using P = SimParameters;
using O = OutputSchedule;

// clang-format off
const std::array<ParameterRow, 21> table{{
  {"grains", 'N', "number of grains", "1", "in [1, 2^31)", "number of disks N", &P::grains,
   [](double v, const P&) { return v > 0 && v < 2147483648.0; }},
  {"inertial_number", 'I', "inertial number I", "1", "> 0", "I = shear rate sqrt(m/P)", &P::inertial_number, positive},
  {"cohesion_number", 0, "cohesion number eta", "1", ">= 0", "eta = gamma^2 / (2 k_n P)", &P::cohesion_number, non_negative},
  {"strain", 0, "total strain", "1", "> 0", "total shear strain", &P::strain, positive},
  {"seed", 0, "random seed", "1", "an integer >= 0", "random seed of the start", &P::seed, anything},
  {"stiffness", 0, "normal stiffness k_n/P", "P", "> 0", "k_n / P", &P::stiffness, positive},
  {"stiffness_ratio", 0, "stiffness ratio k_t/k_n", "1", ">= 0", "k_t / k_n", &P::stiffness_ratio, non_negative},
  {"friction", 0, "friction coefficient mu", "1", ">= 0", "Coulomb friction coefficient mu", &P::friction, non_negative},
  {"restitution", 0, "restitution e", "1", "in (0, 1]", "restitution e of a binary collision", &P::restitution,
   [](double v, const P&) { return v > 0 && v <= 1; }},
  {"diameter_min", 0, "smallest diameter", "d", "> 0", "smallest diameter / d", &P::diameter_min, positive},
  {"diameter_max", 0, "largest diameter", "d", ">= the smallest diameter", "largest diameter / d", &P::diameter_max,
   [](double v, const P& p) { return v >= p.diameter_min && std::isfinite(v); }},
  {"time_step", 0, "time step dt/t_c", "t_c", "> 0", "dt / t_c (t_c: collision time of the lightest pair)", &P::time_step, positive},
  {"pressure_damping", 0, "pressure damping g_P", "sqrt(m P)", "> 0 (inf fixes H)",
   "g_P of dH/dt = (sigma_yy - P) L / g_P; inf fixes H", &P::pressure_damping, [](double v, const P&) { return v > 0; }},
  {"aspect_ratio", 0, "aspect ratio L/H", "1", "> 0", "L / H at solid fraction 0.8", &P::aspect_ratio, positive},
  {"initial_solid_fraction", 0, "initial solid fraction", "1", "in (0, 0.5] (random deposition without contact)",
   "solid fraction of the contact-free start", &P::initial_solid_fraction, [](double v, const P&) { return v > 0 && v <= 0.5; }},
  {"skin", 0, "Verlet skin", "d", "> 0", "Verlet-list skin / d", &P::skin, positive},
  {"frame_every", 0, "frame interval", "strain", "> 0", "strain between configurations written", &O::frame_every, positive},
  {"observe_every", 0, "observation interval", "strain", "> 0", "strain between observable samples", &O::observe_every, positive},
  {"checkpoint_every", 0, "checkpoint interval", "strain", "> 0", "strain between checkpoints", &O::checkpoint_every, positive},
  {"coulomb_limit", 0, "Coulomb limit", "", "elastic or total",
   "friction limited by the elastic normal force k_n h (elastic) or by the total f_n (total)", &P::coulomb_limit, anything, true},
  {"dashpot_pull", 0, "dashpot pull", "", "yes or no (true or false)",
   "let the dashpot pull as grains separate (no: k_n h + g_n dh/dt clipped at 0)", &P::dashpot_pull, anything, true},
}};
// clang-format on

/// The shortest text that reads back as the same double ("0.1", not 0.10000000000000001).
std::string shortest(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

[[noreturn]] void refuse(const ParameterRow& row, const std::string& text) {
  throw ParameterError(std::string(row.key), std::string(row.name) + " must be " + std::string(row.rule) +
                                                 "; got '" + text + "'");
}

template <class T>
T parse_integer(const ParameterRow& row, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const long long signed_value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE) refuse(row, text);
  if constexpr (std::is_unsigned_v<T>) {
    if (signed_value < 0) refuse(row, text);
  }
  return static_cast<T>(signed_value);
}

double parse_double(const ParameterRow& row, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') refuse(row, text);
  return v;
}

/// The row's member in `run`, typed, given to `use`.
template <class Use>
decltype(auto) with_field(const ParameterRow& row, RunParameters& run, Use&& use) {
  return std::visit(
      [&](auto member) -> decltype(auto) {
        using Member = decltype(member);
        if constexpr (std::is_same_v<Member, double OutputSchedule::*>) return use(run.output.*member);
        else return use(run.physics.*member);
      },
      row.field);
}

/// Number of the rows of the physics.
bool is_physics(const ParameterRow& row) { return !std::holds_alternative<double OutputSchedule::*>(row.field); }

void check_row(const ParameterRow& row, const RunParameters& run) {
  auto& mutable_run = const_cast<RunParameters&>(run);  // read only
  with_field(row, mutable_run, [&](auto& value) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, std::string>) {
      if (value != "elastic" && value != "total") refuse(row, value);
    } else if constexpr (!std::is_same_v<T, bool>) {
      if (!row.accepts(static_cast<double>(value), run.physics)) refuse(row, text_of(row, run));
    }
  });
}

}  // namespace

std::span<const ParameterRow> run_parameter_table() { return table; }

std::string flag_of(std::string_view key) {
  std::string flag(key);
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

std::string text_of(const ParameterRow& row, const RunParameters& run) {
  return with_field(row, const_cast<RunParameters&>(run), [](auto& value) -> std::string {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, std::string>) return value;
    else if constexpr (std::is_same_v<T, bool>) return value ? "yes" : "no";
    else if constexpr (std::is_integral_v<T>) return std::to_string(value);
    else return shortest(value);
  });
}

void set_from_text(const ParameterRow& row, RunParameters& run, const std::string& text) {
  with_field(row, run, [&](auto& value) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, std::string>) {
      value = text;
    } else if constexpr (std::is_same_v<T, bool>) {
      if (text == "yes" || text == "true" || text == "1") value = true;
      else if (text == "no" || text == "false" || text == "0") value = false;
      else refuse(row, text);
    } else if constexpr (std::is_integral_v<T>) {
      value = parse_integer<T>(row, text);
    } else {
      value = parse_double(row, text);
    }
  });
}

void SimParameters::validate() const {
  const RunParameters run{*this, {}};
  for (const ParameterRow& row : table)
    if (is_physics(row)) check_row(row, run);
}

void RunParameters::validate() const {
  for (const ParameterRow& row : table) check_row(row, *this);
}

Parameters RunParameters::to_parameters() const {
  Parameters p;
  for (const ParameterRow& row : table) p[std::string(row.key)] = text_of(row, *this);
  return p;
}

Parameters SimParameters::to_parameters() const {
  const RunParameters run{*this, {}};
  Parameters p;
  for (const ParameterRow& row : table)
    if (is_physics(row)) p[std::string(row.key)] = text_of(row, run);
  return p;
}

namespace {

/// Sets the rows of `run` (the physics rows only, if asked) from their text in `p`.
RunParameters parse_rows(const Parameters& p, bool physics_only) {
  RunParameters run;
  for (const ParameterRow& row : table) {
    if (physics_only && !is_physics(row)) continue;
    const auto it = p.find(std::string(row.key));
    if (it == p.end()) {
      if (row.optional_in_archives) continue;
      throw InputError("parameters lack " + std::string(row.key));
    }
    try {
      set_from_text(row, run, it->second);
    } catch (const ParameterError& e) {
      throw InputError("parameter " + std::string(row.key) + ": " + e.what());
    }
  }
  return run;
}

}  // namespace

RunParameters RunParameters::from_parameters(const Parameters& p) { return parse_rows(p, false); }

// The schedule and other keys (provenance) are not the physics: a checkpoint holds only these.
SimParameters SimParameters::from_parameters(const Parameters& p) { return parse_rows(p, true).physics; }

double damping_ratio(double restitution) {
  const double log_e = std::log(restitution);
  return -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

ContactScales contact_scales(const SimParameters& p, double lightest_pair_mass) {
  ContactScales c{};
  c.shear_rate = p.inertial_number;  // sqrt(P/m) = 1
  c.surface_energy = std::sqrt(2.0 * p.stiffness * p.cohesion_number);
  c.damping_ratio = damping_ratio(p.restitution);
  const double omega0 = std::sqrt(p.stiffness / lightest_pair_mass);
  c.collision_time = std::numbers::pi / (omega0 * std::sqrt(1.0 - c.damping_ratio * c.damping_ratio));
  // Tangential mode of two disks (I = m r²/2): effective mass m_ij / 3.
  const double omega_t = std::sqrt(3.0 * p.stiffness * p.stiffness_ratio / lightest_pair_mass);
  c.stability_limit = 2.0 / std::max(omega0, omega_t);
  c.dt = p.time_step * c.collision_time;
  return c;
}

std::string_view key_of(ParameterRow::Field field) {
  for (const ParameterRow& row : run_parameter_table())
    if (row.field == field) return row.key;
  throw std::logic_error("a run parameter field without a row in the table");
}

}  // namespace gs
