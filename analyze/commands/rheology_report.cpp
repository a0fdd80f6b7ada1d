#include "rheology_report.hpp"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "error.hpp"
#include "json.hpp"

namespace gs::analyze {

std::string rheology_json(const Rheology& r) {
  auto est = [](const Estimate& e) { return Json().number("mean", e.mean).number("error", e.error); };
  return Json()
      .text("source", r.source)
      .number("inertial_number", r.inertial_number)
      .number("measured_inertial_number", r.measured_inertial_number)
      .number("cohesion_number", r.cohesion_number)
      .number("steady_from_strain", r.steady_strain)
      .integer("samples", static_cast<long long>(r.samples))
      .integer("steady_samples", static_cast<long long>(r.steady_samples))
      .object("solid_fraction", est(r.solid_fraction))
      .object("sigma_yy", est(r.pressure))
      .object("shear_stress", est(r.shear_stress))
      .object("effective_friction", est(r.friction))
      .object("coordination", est(r.coordination))
      .boolean("steady", r.steady)
      .text("verdict", r.verdict)
      .text("flow_state", r.flow_state)
      .text("flow_verdict", r.flow_verdict)
      .number("localisation", r.localisation)
      .number("loosest_ratio", r.loosest_ratio)
      .boolean("law_point", r.law_point())
      .str();
}


Rheology rheology_from_report(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the rheology report");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a JSON rheology report (" + e.what() + ")");
  }
  auto item = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw InputError(path + ": the rheology report has no '" + key + "'");
    return j[key];
  };
  // null (a non-finite value written by rheology_json) reads as NaN.
  auto number = [&](const nlohmann::json& v, const std::string& what) {
    if (v.is_null()) return double(NAN);
    if (!v.is_number()) throw InputError(path + ": '" + what + "' is not a number");
    return v.get<double>();
  };
  auto estimate = [&](const char* key) {
    const auto& v = item(key);
    Estimate e;
    if (!v.is_object() || !v.contains("mean") || !v.contains("error"))
      throw InputError(path + ": '" + key + "' has no mean and error");
    e.mean = number(v["mean"], std::string(key) + ".mean");
    e.error = number(v["error"], std::string(key) + ".error");
    if (e.error < 0) throw InputError(path + ": '" + key + ".error' is negative: " + show(e.error));
    return e;
  };
  auto text = [&](const char* key) {
    const auto& v = item(key);
    if (!v.is_string()) throw InputError(path + ": '" + key + "' is not text");
    return v.get<std::string>();
  };
  Rheology r;
  r.source = text("source");
  r.inertial_number = number(item("inertial_number"), "inertial_number");
  r.measured_inertial_number = number(item("measured_inertial_number"), "measured_inertial_number");
  r.cohesion_number = number(item("cohesion_number"), "cohesion_number");
  if (!(r.inertial_number > 0) || !std::isfinite(r.inertial_number))
    throw InputError(path + ": 'inertial_number' must be > 0; got " + show(r.inertial_number));
  if (!(r.cohesion_number >= 0) || !std::isfinite(r.cohesion_number))
    throw InputError(path + ": 'cohesion_number' must be >= 0; got " + show(r.cohesion_number));
  r.steady_strain = number(item("steady_from_strain"), "steady_from_strain");
  r.solid_fraction = estimate("solid_fraction");
  r.pressure = estimate("sigma_yy");
  r.shear_stress = estimate("shear_stress");
  r.friction = estimate("effective_friction");
  r.coordination = estimate("coordination");
  if (!item("steady").is_boolean()) throw InputError(path + ": 'steady' is not true or false");
  r.steady = item("steady").get<bool>();
  r.verdict = text("verdict");
  r.flow_state = text("flow_state");
  r.flow_verdict = text("flow_verdict");
  r.localisation = number(item("localisation"), "localisation");
  r.loosest_ratio = number(item("loosest_ratio"), "loosest_ratio");
  return r;
}

}  // namespace gs::analyze
