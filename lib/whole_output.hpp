// An output file that appears under its name only complete (docs/reliability.md): written to a
// temporary beside it and renamed onto it when it is complete, so that a failure leaves the
// file that was there before, never half of a new one.
#pragma once

#include <string>

namespace gs {

/// Where an output named `path` lands: a symlink followed to its target (also one whose target
/// does not exist yet: a writer creates it there, and the link stays), else the name itself;
/// and, when that exists and is not a regular file, what it is ("a FIFO", "a directory", ...),
/// else empty. Throws InputError for a link that cannot be read. The one rule of every writer's
/// target (WholeOutput, ArchiveWriter) and of refuse_same_files.
struct OutputTarget {
  std::string path;
  std::string kind;
  bool node = false;  ///< a FIFO or a character device: written through, never replaced
};
OutputTarget output_target(const std::string& path);

/// Whether another process holds the file's lock (flock): a running gs-sim's output or journal.
bool held_by_a_writer(const std::string& path);

/// What of a run a write to `path` would destroy: empty when nothing; else what it is: a file a
/// running gs-sim holds locked (with `lock`: its output or journal), a gs-sim checkpoint (a
/// killed run's state for --resume), or a killed run's journal (NAME.journal with
/// NAME.checkpoint beside it). Every writer refuses these (WholeOutput, the archive writer, gs-sim).
std::string run_file_kind(const std::string& path, bool lock = true);

/// A regular file, or a name not taken yet, goes through a temporary that commit() renames onto
/// it (onto a symlink's target: the link stays). A FIFO or a character device (/dev/null, a
/// terminal) is written directly: it has no "complete", and a rename would replace the node. A
/// directory, a block device or a socket is refused (InputError naming the path and what it
/// is). Destroyed without commit(), it removes its temporary.
class WholeOutput {
 public:
  explicit WholeOutput(const std::string& path);
  ~WholeOutput();
  WholeOutput(const WholeOutput&) = delete;
  WholeOutput& operator=(const WholeOutput&) = delete;

  /// Where to open the output for writing (the temporary, or the path itself when direct).
  const std::string& write_path() const { return m_direct ? m_path : m_temp; }
  bool direct() const { return m_direct; }
  /// Renames the complete temporary onto the output's name; throws InputError when it cannot.
  void commit();

 private:
  std::string m_path, m_target, m_temp;
  bool m_direct = false, m_committed = false;
};

}  // namespace gs
