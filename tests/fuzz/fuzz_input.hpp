// Shared by the fuzz targets: the input bytes as a file (the readers open paths), in memory.
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace gs::fuzz {

/// An anonymous in-memory file holding the bytes, named by its /proc/self/fd path.
class MemoryFile {
 public:
  MemoryFile(const void* data, std::size_t size) {
    m_fd = ::memfd_create("gs-fuzz", MFD_CLOEXEC);
    if (m_fd < 0) throw std::runtime_error("memfd_create failed");
    const auto* bytes = static_cast<const char*>(data);
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(m_fd, bytes + done, size - done);
      if (n <= 0) throw std::runtime_error("write to memfd failed");
      done += static_cast<std::size_t>(n);
    }
    m_path = "/proc/self/fd/" + std::to_string(m_fd);
  }
  ~MemoryFile() { ::close(m_fd); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  const std::string& path() const { return m_path; }

 private:
  int m_fd = -1;
  std::string m_path;
};

}  // namespace gs::fuzz
