// The run driver of gs-sim: the output schedule, the journal and the archive, checkpoints and
// resumption, the progress bar and the summary, apart from the physics (Simulation).
#pragma once

#include <string>

#include "frame.hpp"
#include "run_parameters.hpp"

namespace gs::sim {

/// What /parameters' `init` says of a run that began from a deposition, not from a frame.
inline constexpr const char* no_init = "random contact-free deposition";

struct RunRequest {
  RunParameters parameters;  ///< physics and output schedule (ignored when resuming)
  std::string output;        ///< *.h5 archive, another name a stream, "-" a stream on stdout
  std::string init;          ///< FILE[:FRAME] to start from, or empty for a random deposition
  std::string summary;       ///< JSON summary file, or empty
  bool resume = false;       ///< continue from the checkpoint beside `output`
  bool force = false;        ///< start anew over a killed run's checkpoint and journal
  bool progress = false;     ///< draw a progress bar on stderr
  /// The parameters the command line set explicitly (key → text), checked against a resumed
  /// run and against the frame of --init.
  Parameters given;
  /// Recorded in the journal's header beside the parameters (command line, threads, version).
  Parameters provenance;
  /// Values a --config file gave for what the run derives (collision_time,
  /// time_step_absolute): a run whose own differ is refused, before any output. `config`
  /// names the file.
  Parameters derived;
  std::string config;
};

/// Runs (or resumes) to the end. A divergence keeps every frame up to it and throws
/// InputError; bad files throw InputError, parameters that cannot make a run ParameterError.
void run(const RunRequest& request);

/// Frame FRAME (default: the last) of FILE[:FRAME]; throws InputError.
Frame read_init_frame(const std::string& spec);
/// The FILE of FILE[:FRAME].
std::string init_path(const std::string& spec);

}  // namespace gs::sim
