// An output file that appears under its name only complete (docs/reliability.md): written to a
// temporary beside it and renamed onto it when it is complete, so that a failure leaves the
// file that was there before, never half of a new one.
#pragma once

#include <string>

namespace gs {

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
