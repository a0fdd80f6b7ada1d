#include "parameters.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "error.hpp"

namespace gs::sim {

namespace {

void require(bool ok, const std::string& name, double value, const std::string& rule) {
  if (!ok) throw UsageError("--" + name + " must be " + rule + "; got " + show(value));
}

std::string text(double v) { return show(v); }

}  // namespace

void SimParameters::validate() const {
  require(grains > 0, "grains", double(grains), "> 0");
  require(grains < (std::int64_t(1) << 31), "grains", double(grains), "< 2^31");
  require(inertial_number > 0 && std::isfinite(inertial_number), "inertial-number", inertial_number, "> 0");
  require(cohesion_number >= 0 && std::isfinite(cohesion_number), "cohesion-number", cohesion_number, ">= 0");
  require(strain > 0 && std::isfinite(strain), "strain", strain, "> 0");
  require(stiffness > 0 && std::isfinite(stiffness), "stiffness", stiffness, "> 0");
  require(stiffness_ratio >= 0 && std::isfinite(stiffness_ratio), "stiffness-ratio", stiffness_ratio, ">= 0");
  require(friction >= 0 && std::isfinite(friction), "friction", friction, ">= 0");
  require(restitution > 0 && restitution <= 1, "restitution", restitution, "in (0, 1]");
  require(diameter_min > 0 && std::isfinite(diameter_min), "diameter-min", diameter_min, "> 0");
  require(diameter_max >= diameter_min && std::isfinite(diameter_max), "diameter-max", diameter_max,
          ">= diameter-min");
  require(time_step > 0 && std::isfinite(time_step), "time-step", time_step, "> 0");
  require(pressure_damping > 0, "pressure-damping", pressure_damping, "> 0 (inf fixes H)");
  require(aspect_ratio > 0 && std::isfinite(aspect_ratio), "aspect-ratio", aspect_ratio, "> 0");
  require(initial_solid_fraction > 0 && initial_solid_fraction <= 0.5, "initial-solid-fraction",
          initial_solid_fraction, "in (0, 0.5] (random deposition without contact)");
  require(skin > 0 && std::isfinite(skin), "skin", skin, "> 0");
  require(frame_every > 0 && std::isfinite(frame_every), "frame-every", frame_every, "> 0");
  require(observe_every > 0 && std::isfinite(observe_every), "observe-every", observe_every, "> 0");
  require(checkpoint_every > 0 && std::isfinite(checkpoint_every), "checkpoint-every",
          checkpoint_every, "> 0");
  if (coulomb_limit != "elastic" && coulomb_limit != "total")
    throw UsageError("--coulomb-limit must be elastic or total; got '" + coulomb_limit + "'");
}

Parameters SimParameters::to_parameters() const {
  return {
      {"grains", std::to_string(grains)},
      {"inertial_number", text(inertial_number)},
      {"cohesion_number", text(cohesion_number)},
      {"strain", text(strain)},
      {"seed", std::to_string(seed)},
      {"stiffness", text(stiffness)},
      {"stiffness_ratio", text(stiffness_ratio)},
      {"friction", text(friction)},
      {"restitution", text(restitution)},
      {"diameter_min", text(diameter_min)},
      {"diameter_max", text(diameter_max)},
      {"time_step", text(time_step)},
      {"pressure_damping", text(pressure_damping)},
      {"aspect_ratio", text(aspect_ratio)},
      {"initial_solid_fraction", text(initial_solid_fraction)},
      {"skin", text(skin)},
      {"frame_every", text(frame_every)},
      {"observe_every", text(observe_every)},
      {"checkpoint_every", text(checkpoint_every)},
      {"coulomb_limit", coulomb_limit},
      {"dashpot_pull", dashpot_pull ? "yes" : "no"},
  };
}

SimParameters SimParameters::from_parameters(const Parameters& p) {
  SimParameters s;
  auto number = [&](const char* key, double& out) {
    auto it = p.find(key);
    if (it == p.end()) throw InputError(std::string("parameters lack ") + key);
    out = std::stod(it->second);
  };
  double grains = 0, seed = 0;
  number("grains", grains);
  s.grains = static_cast<std::int64_t>(grains);
  number("seed", seed);
  s.seed = std::stoull(p.at("seed"));
  number("inertial_number", s.inertial_number);
  number("cohesion_number", s.cohesion_number);
  number("strain", s.strain);
  number("stiffness", s.stiffness);
  number("stiffness_ratio", s.stiffness_ratio);
  number("friction", s.friction);
  number("restitution", s.restitution);
  number("diameter_min", s.diameter_min);
  number("diameter_max", s.diameter_max);
  number("time_step", s.time_step);
  number("pressure_damping", s.pressure_damping);
  number("aspect_ratio", s.aspect_ratio);
  number("initial_solid_fraction", s.initial_solid_fraction);
  number("skin", s.skin);
  number("frame_every", s.frame_every);
  number("observe_every", s.observe_every);
  number("checkpoint_every", s.checkpoint_every);
  // The contact-law variants came later: runs without them used the defaults.
  if (auto it = p.find("coulomb_limit"); it != p.end()) s.coulomb_limit = it->second;
  if (auto it = p.find("dashpot_pull"); it != p.end()) {
    if (it->second != "yes" && it->second != "no")
      throw InputError("parameter dashpot_pull must be yes or no; got '" + it->second + "'");
    s.dashpot_pull = it->second == "yes";
  }
  return s;
}

ContactScales contact_scales(const SimParameters& p, double lightest_pair_mass) {
  ContactScales c{};
  c.shear_rate = p.inertial_number;  // sqrt(P/m) = 1
  c.surface_energy = std::sqrt(2.0 * p.stiffness * p.cohesion_number);
  const double log_e = std::log(p.restitution);
  c.damping_ratio = -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
  const double omega0 = std::sqrt(p.stiffness / lightest_pair_mass);
  c.collision_time = std::numbers::pi / (omega0 * std::sqrt(1.0 - c.damping_ratio * c.damping_ratio));
  // Tangential mode of two disks (I = m r²/2): effective mass m_ij / 3.
  const double omega_t = std::sqrt(3.0 * p.stiffness * p.stiffness_ratio / lightest_pair_mass);
  c.stability_limit = 2.0 / std::max(omega0, omega_t);
  c.dt = p.time_step * c.collision_time;
  return c;
}

}  // namespace gs::sim
