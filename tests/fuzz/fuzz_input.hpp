// Shared by the fuzz targets: the input bytes as a file (the readers open paths), on a memory
// file system. (An anonymous memfd does not do: HDF5 resolves the path's links, and a memfd's
// link names a file that does not exist.)
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace gs::fuzz {

/// The bytes in a file of this process's own (removed again at its end).
class MemoryFile {
 public:
  /// `suffix` tells two files of one input apart.
  MemoryFile(const void* data, std::size_t size, const std::string& suffix = "") {
    const std::string directory = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    m_path = directory + "/gs-fuzz-" + std::to_string(::getpid()) + suffix;
    const int fd = ::open(m_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0) throw std::runtime_error("cannot create " + m_path);
    const auto* bytes = static_cast<const char*>(data);
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd, bytes + done, size - done);
      if (n <= 0) {
        ::close(fd);
        throw std::runtime_error("cannot write " + m_path);
      }
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~MemoryFile() { ::unlink(m_path.c_str()); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  const std::string& path() const { return m_path; }

 private:
  std::string m_path;
};

}  // namespace gs::fuzz
