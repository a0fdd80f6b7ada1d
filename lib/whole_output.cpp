#include "whole_output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "error.hpp"

namespace gs {

OutputTarget output_target(const std::string& path) {
  namespace fs = std::filesystem;
  OutputTarget out{path, "", false};
  fs::path target(path);
  std::error_code absent;  // a name that does not exist is no link, and no node
  for (int hops = 0; hops < 16 && fs::is_symlink(fs::symlink_status(target, absent)); ++hops) {
    std::error_code error;
    const fs::path next = fs::read_symlink(target, error);
    if (error) throw InputError("cannot follow the link " + path + ": " + error.message());
    target = next.is_absolute() ? next : target.parent_path() / next;
    out.path = target.lexically_normal().string();
  }
  const auto status = fs::status(target, absent);
  if (!fs::exists(status) || fs::is_regular_file(status)) return out;
  out.node = fs::is_fifo(status) || fs::is_character_file(status);
  out.kind = fs::is_directory(status)        ? "a directory"
             : fs::is_character_file(status) ? "a character device"
             : fs::is_block_file(status)     ? "a block device"
             : fs::is_fifo(status)           ? "a FIFO"
             : fs::is_socket(status)         ? "a socket"
                                             : "not a regular file";
  return out;
}

bool held_by_a_writer(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return held;
}

std::string run_file_kind(const std::string& path, bool lock) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return "";
  if (lock && held_by_a_writer(path)) return "being written by a running gs-sim (its lock is held)";
  std::string kind;
  if (const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
    char magic[6] = {};
    if (::read(fd, magic, sizeof magic) == static_cast<ssize_t>(sizeof magic) && std::memcmp(magic, "GSCKPT", sizeof magic) == 0)
      kind = "a gs-sim checkpoint (a killed run's state, which --resume continues)";
    ::close(fd);
  }
  const std::string suffix = ".journal";
  if (kind.empty() && path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0 &&
      fs::exists(path.substr(0, path.size() - suffix.size()) + ".checkpoint", error))
    kind = "the journal of a killed run (its checkpoint is beside it; --resume continues it)";
  return kind;
}

WholeOutput::WholeOutput(const std::string& path) : m_path(path) {
  const OutputTarget target = output_target(path);
  if (target.node) {
    m_direct = true;
    return;
  }
  if (!target.kind.empty()) throw InputError(path + " is " + target.kind + ": give a file name for the output");
  if (const std::string owner = run_file_kind(target.path); !owner.empty())
    throw InputError(path + " is " + owner + ": writing it would lose that run; give another name");
  m_target = target.path;
  const std::filesystem::path name(m_target);
  m_temp = (name.parent_path() / ("." + name.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
}

WholeOutput::~WholeOutput() {
  if (!m_direct && !m_committed) std::remove(m_temp.c_str());
}

void WholeOutput::commit() {
  if (m_direct || m_committed) return;
  std::error_code failed;
  std::filesystem::rename(m_temp, m_target, failed);
  if (failed) throw InputError("cannot write " + m_path + ": " + failed.message());
  m_committed = true;
}

}  // namespace gs
