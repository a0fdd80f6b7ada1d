#include "text_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "archive.hpp"
#include "error.hpp"

namespace gs {

void write_text_file(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw InputError("cannot write to stdout: " + std::string(std::strerror(errno)));
    return;
  }
  const std::string target = ArchiveWriter::resolve_target(path);
  const std::string temp = target + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(temp.c_str(), "wx");
  if (!f) throw InputError("cannot write " + path + ": " + std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
  const int error = errno;
  if (std::fclose(f) != 0 || !written) {
    const int reason = written ? errno : error;
    std::remove(temp.c_str());
    throw InputError("cannot write " + path + ": " + std::strerror(reason));
  }
  std::error_code failed;
  std::filesystem::rename(temp, target, failed);
  if (failed) {
    std::remove(temp.c_str());
    throw InputError("cannot write " + path + ": " + failed.message());
  }
}

}  // namespace gs
