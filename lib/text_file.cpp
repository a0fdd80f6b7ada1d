#include "text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "error.hpp"
#include "whole_output.hpp"

namespace gs {

void write_text_file(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw InputError("cannot write to stdout: " + std::string(std::strerror(errno)));
    return;
  }
  WholeOutput output(path);
  std::FILE* f = std::fopen(output.write_path().c_str(), "w");
  if (!f) throw InputError("cannot write " + path + ": " + std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
  const int error = errno;
  if (std::fclose(f) != 0 || !written) throw InputError("cannot write " + path + ": " + std::strerror(written ? errno : error));
  output.commit();
}

}  // namespace gs
