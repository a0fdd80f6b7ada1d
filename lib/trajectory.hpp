// Trajectory readers and writers: one interface over the HDF5 archive and the framed stream.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "frame.hpp"

namespace gs {

/// One item of a trajectory, in step order; at equal steps a Frame precedes its Observables.
using Record = std::variant<Frame, Observables>;

/// Sequential reader. next() yields records until the end; a damaged tail (truncation, a CRC
/// mismatch) ends the sequence after the last complete record and is described by problem().
class TrajectoryReader {
 public:
  virtual ~TrajectoryReader() = default;
  virtual const Parameters& parameters() const = 0;
  virtual std::optional<Record> next() = 0;
  /// Empty when the trajectory ended cleanly; otherwise what was wrong with its tail.
  virtual const std::string& problem() const = 0;
  /// Name of the source, for messages ("-" reads as "stdin").
  virtual const std::string& source() const = 0;
};

/// Sequential writer. Nothing is final until close(); an archive becomes visible under its name
/// only then (temporary file + rename), a stream gets its end-of-stream record then.
class TrajectoryWriter {
 public:
  virtual ~TrajectoryWriter() = default;
  virtual void write(const Frame& frame) = 0;
  virtual void write(const Observables& observables) = 0;
  void write(const Record& record);
  virtual void close() = 0;
  /// The source of what was written was damaged (its problem()); an archive records it, a
  /// stream cannot (its end record still closes it).
  virtual void note_incomplete(const std::string& problem) { (void)problem; }
};

enum class Format { stream, archive };

/// The format a path implies: "-" and anything but *.h5 / *.hdf5 / *.h5md is a stream.
Format format_for(const std::string& path);

/// Whether `path` can be read only once, in order: stdin ("-"), a FIFO, a character device
/// (the /dev/fd/N of a shell's <(...)). Such a run is a stream, and what needs a second reading
/// (a steady state found before its frames) must do without.
bool readable_once(const std::string& path);

/// Opens an archive or a stream (detected from its first bytes); "-" is stdin.
std::unique_ptr<TrajectoryReader> open_reader(const std::string& path);
/// refuse_same_files for one input and one output.
void refuse_overwriting(const std::string& input, const std::string& output);

/// A file a command reads or writes, by its role ("--output", "--summary", "--config").
struct NamedFile {
  std::string role, path;
};
/// Throws UsageError when an output is the same file as an input or as another output (the
/// same name, also through another path or a link, or the same inode): writing it would destroy
/// the other, and the run would read or leave what it wrote. "-" and empty paths pass.
void refuse_same_files(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs);

/// Opens a writer of the given format; "-" is stdout (stream only).
std::unique_ptr<TrajectoryWriter> open_writer(const std::string& path, Format format,
                                              const Parameters& parameters);

}  // namespace gs
