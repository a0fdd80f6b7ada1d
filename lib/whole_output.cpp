#include "whole_output.hpp"

#include <unistd.h>

#include <cstdio>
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

WholeOutput::WholeOutput(const std::string& path) : m_path(path) {
  const OutputTarget target = output_target(path);
  if (target.node) {
    m_direct = true;
    return;
  }
  if (!target.kind.empty()) throw InputError(path + " is " + target.kind + ": give a file name for the output");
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
