// Fuzz target: gs-analyze import on an arbitrary atom dump and contact dump (mutations of real
// LAMMPS dumps, from the corpus): an input holding a line "%%" is the atoms before it and the
// contacts after it. A damaged dump must be an InputError, never a crash, a hang or another
// exception.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "error.hpp"
#include "fuzz_input.hpp"
#include "lammps_import.hpp"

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
  try {
    gs::analyze::import_lammps(import, "fuzz");
  } catch (const gs::InputError&) {
  }
  ::unlink(import.output.c_str());
  return 0;
}
