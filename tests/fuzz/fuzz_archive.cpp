// Fuzz target: the archive reader on arbitrary bytes (mutations of real archives, from the
// corpus). A damaged archive must be an InputError, never a crash or another exception.
#include <H5Epublic.h>

#include <cstddef>
#include <cstdint>

#include "archive.hpp"
#include "error.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the library's own error stack stays quiet
  gs::fuzz::MemoryFile file(data, size);
  try {
    gs::ArchiveReader reader(file.path());
    while (auto record = reader.next())
      if (const auto* frame = std::get_if<gs::Frame>(&*record)) frame->validate();
  } catch (const gs::InputError&) {
  }
  return 0;
}
