// Fuzz target: gs-analyze import on an arbitrary atom dump (mutations of real LAMMPS dumps, from
// the corpus). A damaged dump must be an InputError, never a crash, a hang or another exception.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "error.hpp"
#include "fuzz_input.hpp"
#include "lammps_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gs::fuzz::MemoryFile file(data, size);
  gs::analyze::LammpsImport import;
  import.input = file.path();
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
