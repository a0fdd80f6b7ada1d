// Fuzz target: the checkpoint loader. A mutated byte is caught by the checkpoint's CRC-32;
// to reach the parser and the state's validation behind it, the target takes the input as the
// content after the magic and appends the correct checksum itself. Whatever it loads must be a
// state a run can step from; anything else must be an InputError.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "error.hpp"
#include "fuzz_input.hpp"
#include "simulation.hpp"
#include "stream.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes = "GSCKPT06";
  bytes.append(reinterpret_cast<const char*>(data), size);
  const std::uint32_t crc = gs::crc32(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  gs::fuzz::MemoryFile file(bytes.data(), bytes.size());
  try {
    std::vector<std::int64_t> extra;
    gs::sim::Simulation s = gs::sim::Simulation::load_checkpoint(file.path(), extra);
    if (s.size() <= 4096) s.step();  // a loaded state must step (or diverge cleanly)
  } catch (const gs::InputError&) {
  } catch (const gs::sim::Divergence&) {
  }
  return 0;
}
