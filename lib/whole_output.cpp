#include "whole_output.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "error.hpp"

namespace gs {

WholeOutput::WholeOutput(const std::string& path) : m_path(path) {
  namespace fs = std::filesystem;
  fs::path target(path);
  std::error_code error;
  if (fs::is_symlink(fs::symlink_status(target, error))) {
    target = fs::weakly_canonical(target, error);
    if (error) throw InputError("cannot follow the link " + path + ": " + error.message());
  }
  const auto status = fs::status(target, error);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (fs::is_fifo(status) || fs::is_character_file(status)) {
      m_direct = true;
      return;
    }
    const char* kind = fs::is_directory(status)    ? "a directory"
                       : fs::is_block_file(status) ? "a block device"
                       : fs::is_socket(status)     ? "a socket"
                                                   : "not a regular file";
    throw InputError(path + " is " + std::string(kind) + ": give a file name for the output");
  }
  m_target = target.string();
  m_temp = (target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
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
