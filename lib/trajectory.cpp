#include "trajectory.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <cstring>

#include "archive.hpp"
#include "error.hpp"
#include "stream.hpp"

namespace gs {

void TrajectoryWriter::write(const Record& record) {
  std::visit([this](const auto& item) { write(item); }, record);
}

Format format_for(const std::string& path) {
  for (const char* ext : {".h5", ".hdf5", ".h5md"}) {
    const std::size_t n = std::strlen(ext);
    if (path.size() > n && path.compare(path.size() - n, n, ext) == 0) return Format::archive;
  }
  return Format::stream;
}

bool readable_once(const std::string& path) {
  if (path == "-") return true;
  struct stat status {};
  return ::stat(path.c_str(), &status) == 0 && (S_ISFIFO(status.st_mode) || S_ISCHR(status.st_mode));
}

std::unique_ptr<TrajectoryReader> open_reader(const std::string& path) {
  // Read once and in order: a stream, whose reader checks its magic itself (peeking at its
  // first bytes here would lose them).
  if (readable_once(path)) return std::make_unique<StreamReader>(path);
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw InputError("cannot open " + path + ": " + std::strerror(errno));
  unsigned char magic[8] = {};
  const std::size_t got = std::fread(magic, 1, 8, file);
  const bool failed = std::ferror(file) != 0;
  const int error = errno;
  std::fclose(file);
  // A directory opens for reading on Linux and fails at the first read (EISDIR).
  if (failed) throw InputError("cannot read " + path + ": " + std::strerror(error));
  if (got == 0) throw InputError(path + ": empty file");
  static constexpr unsigned char hdf5_signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (got == 8 && std::memcmp(magic, hdf5_signature, 8) == 0)
    return std::make_unique<ArchiveReader>(path);
  return std::make_unique<StreamReader>(path);
}

void refuse_overwriting(const std::string& input, const std::string& output) {
  if (input == "-" || output == "-") return;
  struct stat in {}, out {};
  if (::stat(input.c_str(), &in) != 0 || ::stat(output.c_str(), &out) != 0) return;
  if (in.st_dev == out.st_dev && in.st_ino == out.st_ino)
    throw UsageError("the output " + output + " is the input " + input +
                     ": writing it would destroy what is read; choose another output");
}

std::unique_ptr<TrajectoryWriter> open_writer(const std::string& path, Format format,
                                              const Parameters& parameters) {
  if (format == Format::archive) {
    if (path == "-") throw UsageError("an archive cannot be written to stdout; use a stream");
    return std::make_unique<ArchiveWriter>(path, parameters);
  }
  return std::make_unique<StreamWriter>(path, parameters, StreamWriter::Mode::whole);
}

}  // namespace gs
