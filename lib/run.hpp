// A run opened once (docs/trajectory-format.md): ours or another engine's imported, an archive
// or a stream; its parameters as numbers by the one table's keys, its observables, its frames.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "frame.hpp"
#include "run_parameters.hpp"
#include "trajectory.hpp"

namespace gs {

/// The value of a numeric run parameter, or fallback when it is absent or its whole text is not
/// a number ("12abc" is not 12).
double numeric_parameter(const Parameters& p, std::string_view key, double fallback);

/// γ̇ of a run in reduced units (docs/notation.md: γ̇ = I sqrt(P/m) with m = P = 1), from its
/// /parameters; NaN when they do not give a positive finite I.
double shear_rate_of(const Parameters& p);

/// Whether the run was imported from a contact dump with the normal force only (its
/// /parameters say import_tangential_force = absent): σ_xy and μ* cannot be had from it.
bool tangential_forces_absent(const Parameters& p);

/// A run, opened once. An archive gives its observables and any frame at once; a stream is
/// read once, in order: its observables are those of the records read so far, and reading it
/// to the end for them (all_observables) leaves no frame to read.
class Run {
 public:
  /// Opens an archive or a stream ("-" is stdin); throws InputError naming the file.
  explicit Run(const std::string& path);

  const std::string& source() const { return m_reader->source(); }
  const Parameters& parameters() const { return m_reader->parameters(); }
  /// A numeric parameter by its key (NaN when absent or not a number); `field` names a row of
  /// the run parameter table, so that the key is spelled once (run_parameters.hpp).
  double number(std::string_view key) const { return numeric_parameter(parameters(), key, NAN); }
  double number(ParameterRow::Field field) const { return number(key_of(field)); }
  double inertial_number() const { return number(&SimParameters::inertial_number); }
  double cohesion_number() const { return number(&SimParameters::cohesion_number); }
  double shear_rate() const { return shear_rate_of(parameters()); }
  bool tangential_force_absent() const { return tangential_forces_absent(parameters()); }

  bool is_archive() const { return m_archive != nullptr; }
  /// Frames of an archive; 0 for a stream (not known before its end).
  std::size_t frame_count() const;
  /// Frame `index` of an archive; InputError for a stream or an index past the end.
  Frame frame(std::size_t index) const;
  /// The first frame of an archive at `strain` or later, by its index (no frame decoded); none
  /// when every frame is earlier. InputError for a stream.
  std::optional<Frame> first_frame_from(double strain) const;

  /// Every observable sample of the run: an archive's from its index, a stream's by reading it
  /// to the end (frames skipped). What was damaged in the tail is problem().
  std::vector<Observables> all_observables();
  /// The next frame at `from_strain` or later (observables on the way are skipped); none at
  /// the end.
  std::optional<Frame> next_frame(double from_strain = -INFINITY);

  /// Empty when the run ended cleanly; otherwise what was wrong with its tail (a damaged
  /// source, a run that diverged).
  const std::string& problem() const { return m_reader->problem(); }
  TrajectoryReader& reader() { return *m_reader; }

 private:
  std::unique_ptr<TrajectoryReader> m_reader;
  const class ArchiveReader* m_archive = nullptr;
};

}  // namespace gs
