#include "run_input.hpp"

#include <cmath>

#include "archive.hpp"
#include "error.hpp"
#include "options.hpp"
#include "profile.hpp"
#include "run_parameters.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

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

}  // namespace gs::analyze
