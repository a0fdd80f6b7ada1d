#include "rheology.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "archive.hpp"
#include "error.hpp"
#include "json.hpp"
#include "options.hpp"
#include "profile.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

double numeric_parameter(const Parameters& p, const std::string& key, double fallback) {
  const auto it = p.find(key);
  if (it == p.end()) return fallback;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return fallback;
  }
}

double shear_rate_of(const Parameters& p) {
  const double rate = numeric_parameter(p, "inertial_number", NAN);
  return rate > 0 && std::isfinite(rate) ? rate : NAN;
}

Rheology steady_rheology(const std::vector<Observables>& o, double inertial_number, double cohesion_number) {
  Rheology r;
  if (o.size() < 16)
    throw InputError("only " + std::to_string(o.size()) + " observable samples; rheology needs at least 16");
  for (std::size_t k = 0; k < o.size(); ++k) {
    const Observables& x = o[k];
    const char* bad = !std::isfinite(x.pressure)         ? "sigma_yy"
                      : !std::isfinite(x.stress[1])      ? "sigma_xy"
                      : !std::isfinite(x.solid_fraction) ? "the solid fraction"
                      : !std::isfinite(x.coordination)   ? "the coordination"
                      : !std::isfinite(x.strain)         ? "the strain"
                                                          : nullptr;
    if (bad)
      throw InputError("observable sample " + std::to_string(k) + " (step " + std::to_string(x.step) +
                       "): " + bad + " is not finite");
  }
  r.samples = o.size();
  r.inertial_number = inertial_number;
  r.cohesion_number = cohesion_number;
  std::vector<double> nu, p;
  for (const auto& s : o) {
    nu.push_back(s.solid_fraction);
    p.push_back(s.pressure);
  }
  // The steady state begins once both ν and σ_yy have stopped drifting.
  const std::size_t start = std::max(steady_state_start(nu), steady_state_start(p));
  r.steady_strain = o[start].strain;
  std::vector<double> sn, sp, ss, sm, sz;
  for (std::size_t k = start; k < o.size(); ++k) {
    sn.push_back(o[k].solid_fraction);
    sp.push_back(o[k].pressure);
    ss.push_back(-o[k].stress[1]);  // S = −σ_xy (docs/notation.md)
    sz.push_back(o[k].coordination);
  }
  r.steady_samples = sn.size();
  r.solid_fraction = block_average(sn);
  r.pressure = block_average(sp);
  r.shear_stress = block_average(ss);
  // μ* = ⟨S⟩/⟨P⟩, a ratio of means: the mean of S/P is biased where P fluctuates. Its error
  // comes from blocking the linearised series S − μ* P (delta method).
  const double mu = r.shear_stress.mean / r.pressure.mean;
  for (std::size_t k = 0; k < ss.size(); ++k) sm.push_back((ss[k] - mu * sp[k]) / r.pressure.mean);
  r.friction = block_average(sm);
  r.friction.mean = mu;
  r.coordination = block_average(sz);
  // Measured I uses the mean pressure actually reached: I = γ̇ sqrt(m / ⟨σ_yy⟩).
  r.measured_inertial_number = r.inertial_number / std::sqrt(r.pressure.mean);
  const double span = o.back().strain - r.steady_strain;
  if (r.steady_samples < 64 || span < 0.25 * (o.back().strain - o.front().strain)) {
    r.verdict = "not steady: only " + std::to_string(r.steady_samples) + " samples over strain " +
                brief(span) + " after the transient; run longer";
  } else if (std::abs(r.pressure.mean - 1.0) > 3.0 * r.pressure.error + 0.02) {
    r.verdict = "pressure not controlled: <sigma_yy> = " + brief(r.pressure.mean) + " ± " +
                brief(r.pressure.error);
  } else if (r.pressure.error > 0.1) {
    // An oscillating cell height gives a mean near P with an error bar so wide that it cannot
    // tell (a barostat that flips from step to step: gs-sim before its update took in the
    // dashpots, docs/model.md "Pressure control", or another engine's): not a controlled
    // pressure either.
    r.verdict = "pressure not controlled: <sigma_yy> = " + brief(r.pressure.mean) + " ± " +
                brief(r.pressure.error) + ", an error bar above 10 % of P (oscillating cell)";
  } else {
    r.steady = true;
    r.verdict = "steady";
  }
  return r;
}

AnalysisStart analysis_start(const std::string& input, bool given, double strain) {
  if (given) {
    if (!std::isfinite(strain)) throw UsageError("--from-strain must be finite; got " + show(strain));
    return {strain, "--from-strain"};
  }
  if (input == "-") return {-INFINITY, "all frames: a stream on stdin cannot be read twice for its steady state"};
  try {
    const Rheology r = measure_rheology(input, false);
    return {r.steady_strain, "the steady state rheology detects"};
  } catch (const InputError& e) {
    return {-INFINITY, std::string("all frames: no steady state to detect (") + e.what() + ")"};
  }
}

bool tangential_forces_absent(const Parameters& p) {
  const auto it = p.find("import_tangential_force");
  return it != p.end() && it->second == "absent";
}

Rheology measure_rheology(const std::string& path, bool profile) {
  auto reader = open_reader(path);
  if (tangential_forces_absent(reader->parameters()))
    throw InputError(reader->source() + ": imported with the normal contact force only "
                     "(import_tangential_force = absent): sigma_xy and mu* need the tangential force too; "
                     "dump the pair forces' components (compute pair/local fx fy, --contact-columns)");
  std::vector<Observables> o;
  if (const auto* archive = dynamic_cast<const ArchiveReader*>(reader.get())) {
    o = archive->observables();  // an archive keeps them apart: no frame needs decoding
  } else {
    while (auto r = reader->next())
      if (auto* s = std::get_if<Observables>(&*r)) o.push_back(*s);
    report_tail(*reader);
  }
  Rheology r;
  for (const char* key : {"inertial_number", "cohesion_number"})
    if (!std::isfinite(numeric_parameter(reader->parameters(), key, NAN)))
      throw InputError(reader->source() + ": its parameters give no " + key +
                       " (a number): the run cannot be placed on the laws");
  try {
    r = steady_rheology(o, numeric_parameter(reader->parameters(), "inertial_number", NAN),
                        numeric_parameter(reader->parameters(), "cohesion_number", NAN));
  } catch (const InputError& e) {
    throw InputError(reader->source() + ": " + e.what());
  }
  r.source = reader->source();
  // A run that ended early (a divergence, a damaged source) is no point of the laws, whatever
  // its frames before the end show.
  if (!reader->problem().empty()) {
    r.steady = false;
    r.verdict = "ended early (" + reader->problem() + "); " + r.verdict + " over the samples before";
  }
  const double rate = shear_rate_of(reader->parameters());
  if (profile && path == "-") {
    r.flow_verdict = "unknown: a stream on stdin cannot be read again for the profile";
  } else if (profile && std::isfinite(rate)) {
    FlowProfile flow(rate, FlowProfile::Options{});
    auto frames = open_reader(path);
    while (auto record = frames->next())
      if (const auto* f = std::get_if<Frame>(&*record); f && f->strain >= r.steady_strain) flow.add(*f);
    if (flow.frames() >= 2) {
      flow.finish();
      r.flow_state = flow.state();
      r.flow_verdict = flow.verdict();
      r.localisation = flow.localisation();
      r.loosest_ratio = flow.loosest_ratio();
    }
  }
  return r;
}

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
