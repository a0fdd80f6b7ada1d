// How a command takes a run in: its rheology read from the file (observables, and the frames
// of the steady state for the flow state), and where its frame analyses start.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "network.hpp"
#include "rheology.hpp"
#include "run.hpp"

namespace gs::analyze {

/// Reads the observables of the run at `path`; with `profile`, also its frames from the steady
/// state on, for the flow state (a second reading: not for a stream on stdin, "-", whose
/// state stays "unknown"). Throws InputError for fewer than 16 samples.
Rheology measure_rheology(const std::string& path, bool profile = true);

/// The rheology of an opened run from its observables alone (an archive's from its index, a
/// stream's by reading it through): its flow state stays "unknown". Throws InputError as
/// measure_rheology does.
Rheology observed_rheology(Run& run);

/// Where an analysis of a run's frames starts, and why: `--from-strain` when given; else the
/// steady state that `rheology` detects; else (a stream on stdin, which cannot be read twice; a
/// run without enough observables) its first frame. `basis` says which, for the reports.
struct AnalysisStart {
  double strain = -INFINITY;
  std::string basis;
};

/// A run opened for a command's frame analysis: where it starts (AnalysisStart) and the
/// run whose frames the command reads. An archive is opened once (its observables come from its
/// index); a stream file is read through for its steady state and opened again for its frames;
/// stdin is read once, from its first frame.
class FrameInput {
 public:
  FrameInput(const std::string& path, bool given, double strain);
  const AnalysisStart& start() const { return m_start; }
  Run& run() { return *m_run; }
  TrajectoryReader* reader() { return &m_run->reader(); }
  /// Tells on stderr, when the steady state could not be found, that every frame was analysed
  /// (a command calls it once its analysis succeeded).
  void say_start() const;

 private:
  std::string m_note;
  AnalysisStart m_start;
  std::unique_ptr<Run> m_run;
};

/// The friction law of a run's mobilisation (NetworkAnalysis): the values given (the network
/// command's --friction, --stiffness, --coulomb-limit; empty law: not given), else its
/// /parameters; `basis` says which, for the reports. Throws UsageError for a given value out of
/// range.
FrictionLimit friction_limit(const Parameters& p, std::optional<double> friction, std::optional<double> stiffness,
                             std::string law, std::string& basis);

}  // namespace gs::analyze
