// How a command takes a run in: its rheology read from the file (observables, and the frames
// of the steady state for the flow state), and where its frame analyses start.
#pragma once

#include <cmath>
#include <string>

#include "rheology.hpp"

namespace gs::analyze {

/// Reads the observables of the run at `path`; with `profile`, also its frames from the steady
/// state on, for the flow state (a second reading: not for a stream on stdin, "-", whose
/// state stays "unknown"). Throws InputError for fewer than 16 samples.
Rheology measure_rheology(const std::string& path, bool profile = true);

/// Where an analysis of a run's frames starts, and why: `--from-strain` when given; else the
/// steady state that `rheology` detects; else (a stream on stdin, which cannot be read twice; a
/// run without enough observables) its first frame. `basis` says which, for the reports.
struct AnalysisStart {
  double strain = -INFINITY;
  std::string basis;
};
AnalysisStart analysis_start(const std::string& input, bool given, double strain);

}  // namespace gs::analyze
