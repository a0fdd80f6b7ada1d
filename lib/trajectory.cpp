#include "trajectory.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "archive.hpp"
#include "error.hpp"
#include "stream.hpp"
#include "whole_output.hpp"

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


namespace {

/// Whether two names are one file: the same inode when both exist, else the same path once the
/// existing part of each is resolved (links, "..", "./").
bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  // A link is followed as a writer follows it (output_target), also to a file not made yet.
  auto resolved = [](const std::string& name, std::error_code& error) {
    const auto path = std::filesystem::absolute(output_target(name).path, error);
    return error ? path : std::filesystem::weakly_canonical(path, error);
  };
  std::error_code error;
  const auto ca = resolved(a, error);
  if (error) return a == b;
  const auto cb = resolved(b, error);
  return error ? a == b : ca == cb;
}

}  // namespace

void refuse_same_files(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs) {
  auto named = [](const NamedFile& f) { return !f.path.empty() && f.path != "-"; };
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const NamedFile& out = outputs[k];
    if (!named(out)) continue;
    for (const NamedFile& in : inputs)
      if (named(in) && same_file(in.path, out.path))
        throw UsageError("the " + out.role + " " + out.path + " is the " + in.role + " " + in.path +
                         ": writing it would destroy what is read; choose another");
    for (std::size_t other = 0; other < k; ++other)
      if (named(outputs[other]) && same_file(outputs[other].path, out.path))
        throw UsageError("the " + out.role + " " + out.path + " is also the " + outputs[other].role + " " +
                         outputs[other].path + ": one would overwrite the other; choose another");
  }
}

void refuse_overwriting(const std::string& input, const std::string& output) {
  refuse_same_files({{"input", input}}, {{"output", output}});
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
