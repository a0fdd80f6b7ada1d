#include "run_input.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "archive.hpp"
#include "error.hpp"
#include "options.hpp"
#include "profile.hpp"
#include "run.hpp"
#include "run.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

namespace {

AnalysisStart given_start(double strain) {
  if (!std::isfinite(strain)) throw UsageError("--from-strain must be finite; got " + show(strain));
  return {strain, "--from-strain"};
}

}  // namespace

FrameInput::FrameInput(const std::string& path, bool given, double strain) {
  if (given) m_start = given_start(strain);
  m_run = std::make_unique<Run>(path);
  if (given) return;
  if (readable_once(path)) {
    m_start = {-INFINITY, path == "-" ? "all frames: a stream on stdin cannot be read twice for its steady state"
                                      : "all frames: a pipe cannot be read twice for its steady state"};
    return;
  }
  try {
    m_start = {observed_rheology(*m_run).steady_strain, "the steady state rheology detects"};
  } catch (const InputError& e) {
    m_start = {-INFINITY, std::string("all frames: no steady state to detect (") + e.what() + ")"};
    m_note = m_run->source() + ": no steady state to detect (" + e.what() +
             "): analysed every frame, the start included; --from-strain chooses where to begin";
  }
  // An archive's observables came from its index: its frames are all still to read. A stream
  // was read through for them: its frames come from a second opening.
  if (!m_run->is_archive()) m_run = std::make_unique<Run>(path);
}

Rheology observed_rheology(Run& run) {
  if (run.tangential_force_absent())
    throw InputError(run.source() + ": imported with the normal contact force only "
                     "(import_tangential_force = absent): sigma_xy and mu* need the tangential force too; "
                     "dump the pair forces' components (compute pair/local fx fy, --contact-columns)");
  // An archive keeps its observables apart: no frame needs decoding. A stream is read through.
  const std::vector<Observables> o = run.all_observables();
  if (!run.is_archive()) report_tail(run.reader());
  for (const auto field : {&SimParameters::inertial_number, &SimParameters::cohesion_number})
    if (!std::isfinite(run.number(field)))
      throw InputError(run.source() + ": its parameters give no " + std::string(key_of(field)) +
                       " (a number): the run cannot be placed on the laws");
  if (!(run.inertial_number() > 0))
    throw InputError(run.source() + ": its parameters give inertial_number = " + show(run.inertial_number()) +
                     ": I must be > 0");
  if (!(run.cohesion_number() >= 0))
    throw InputError(run.source() + ": its parameters give cohesion_number = " + show(run.cohesion_number()) +
                     ": eta must be >= 0");
  Rheology r;
  try {
    r = steady_rheology(o, run.inertial_number(), run.cohesion_number());
  } catch (const InputError& e) {
    throw InputError(run.source() + ": " + e.what());
  }
  r.source = run.source();
  // A run that ended early (a divergence, a damaged source) is no point of the laws, whatever
  // its frames before the end show.
  if (!run.problem().empty()) {
    r.steady = false;
    r.verdict = "ended early (" + run.problem() + "); " + r.verdict + " over the samples before";
  }
  return r;
}

Rheology measure_rheology(const std::string& path, bool profile) {
  Run run(path);
  Rheology r = observed_rheology(run);
  const double rate = run.shear_rate();
  if (profile && readable_once(path)) {
    r.flow_verdict = path == "-" ? "unknown: a stream on stdin cannot be read again for the profile"
                                 : "unknown: " + path + " is a pipe, which cannot be read again for the profile";
  } else if (profile && std::isfinite(rate)) {
    FlowProfile flow(rate, FlowProfile::Options{});
    // An archive gives its frames from the same opening; a stream file is opened again.
    std::optional<Run> again;
    Run& frames = run.is_archive() ? run : again.emplace(path);
    while (auto f = frames.next_frame(r.steady_strain)) flow.add(*f);
    if (flow.frames() >= 2) {
      flow.finish();
      r.take_flow(flow);
    }
  }
  return r;
}

FrictionLimit friction_limit(const Parameters& p, std::optional<double> friction, std::optional<double> stiffness,
                             std::string law, std::string& basis) {
  FrictionLimit limit;
  limit.friction = friction ? *friction : numeric_parameter(p, key_of(&SimParameters::friction), NAN);
  limit.stiffness = stiffness ? *stiffness : numeric_parameter(p, key_of(&SimParameters::stiffness), NAN);
  if (law.empty()) {
    const auto it = p.find(std::string(key_of(&SimParameters::coulomb_limit)));
    law = it != p.end() ? it->second : "elastic";
  }
  if (law != "elastic" && law != "total")
    throw UsageError("--coulomb-limit must be elastic or total; got '" + law + "'");
  limit.total = law == "total";
  for (const auto& [flag, value] : {std::pair{"friction", friction}, std::pair{"stiffness", stiffness}})
    if (value && !(*value > 0 && std::isfinite(*value)))
      throw UsageError(std::string("--") + flag + " must be > 0 and finite; got " + show(*value));
  basis = limit.known() ? "mu = " + brief(limit.friction) + ", " + law + " limit" +
                              (limit.total ? "" : ", k_n/P = " + brief(limit.stiffness))
                        : "unknown (no friction or stiffness in the run's parameters: pass --friction, "
                          "--stiffness, --coulomb-limit)";
  return limit;
}

void FrameInput::say_start() const {
  // After the analysis, so that a failure stays one line; the frames then included the
  // contact-free start, which moves every average.
  if (!m_note.empty()) std::cerr << "gs-analyze: note: " << m_note << "\n";
}

}  // namespace gs::analyze
