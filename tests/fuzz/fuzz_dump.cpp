// Fuzz target: gs-analyze import on an arbitrary atom dump and contact dump (mutations of real
// LAMMPS dumps, from the corpus): an input holding a line "%%" is the atoms before it and the
// contacts after it. A damaged dump must be an InputError, never a crash, a hang or another
// exception; a dump that imports must give frames of the count its first snapshot claims, and
// no more frames than it has snapshots.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "error.hpp"
#include "fuzz_input.hpp"
#include "lammps_import.hpp"
#include "stream.hpp"

namespace {

/// The count after the first "ITEM: NUMBER OF ATOMS", and the number of snapshots.
std::pair<long long, std::size_t> claimed(std::string_view atoms) {
  const std::string_view item = "ITEM: NUMBER OF ATOMS\n";
  const std::size_t at = atoms.find(item);
  long long count = -1;
  if (at != std::string_view::npos) count = std::atoll(std::string(atoms.substr(at + item.size(), 32)).c_str());
  std::size_t snapshots = 0;
  for (std::size_t k = atoms.find("ITEM: TIMESTEP"); k != std::string_view::npos; k = atoms.find("ITEM: TIMESTEP", k + 1))
    ++snapshots;
  return {count, snapshots};
}

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_dump: %s\n", what);
  std::abort();
}

/// What an import that succeeded wrote, against what its dump claims.
void check_counts(const std::string& output, std::string_view atoms) {
  const auto [count, snapshots] = claimed(atoms);
  gs::StreamReader reader(output);
  std::size_t frames = 0;
  while (const auto record = reader.next()) {
    const auto* f = std::get_if<gs::Frame>(&*record);
    if (!f) continue;
    ++frames;
    if (static_cast<long long>(f->size()) != count) finding("a frame of another grain count than the dump claims");
  }
  if (frames == 0 || frames > snapshots) finding("frames that are not the dump's snapshots");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = bytes.find("\n%%\n");
  const std::size_t atoms = cut == std::string_view::npos ? size : cut + 1;
  gs::fuzz::MemoryFile file(data, atoms);
  std::optional<gs::fuzz::MemoryFile> contacts;
  if (atoms < size) contacts.emplace(data + cut + 4, size - cut - 4, ".local");
  gs::analyze::LammpsImport import;
  import.input = file.path();
  if (contacts) import.contacts = contacts->path();
  import.output = file.path() + ".gs";
  import.pressure = 1.0;
  import.shear_rate = 0.1;
  import.timestep = 1e-3;  // so that a dump without ITEM: TIME goes on to its atoms
  import.density = 1.0;    // and one without masses
  bool imported = false;
  try {
    gs::analyze::import_lammps(import, "fuzz");
    imported = true;
  } catch (const gs::InputError&) {
  }
  if (imported) check_counts(import.output, bytes.substr(0, atoms));
  ::unlink(import.output.c_str());
  return 0;
}
