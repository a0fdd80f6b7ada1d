// Fuzz target: the stream reader on arbitrary bytes. Damage must end the records with a
// problem() or an InputError, never a crash, a hang or another exception; every frame it
// yields must pass validation. A stream's records carry CRC-32s, which reject almost every
// mutation at once; so for inputs whose first byte is even (a stream begins with an odd 'G')
// the target drops that byte and rewrites every record's checksums after the mutation, as a
// faulty writer would produce them, which lets the fuzzer reach the decoders behind the checks.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "error.hpp"
#include "fuzz_input.hpp"
#include "stream.hpp"

namespace {

void rewrite_checksums(std::vector<unsigned char>& b) {
  std::size_t at = 16;  // magic and version
  while (at + 16 <= b.size()) {
    std::uint64_t length = 0;
    std::memcpy(&length, b.data() + at + 4, 8);
    const std::uint32_t header = gs::crc32(b.data() + at, 12);
    std::memcpy(b.data() + at + 12, &header, 4);
    at += 16;
    if (length > b.size() - at || b.size() - at - length < 4) return;
    const std::uint32_t payload = gs::crc32(b.data() + at, static_cast<std::size_t>(length));
    std::memcpy(b.data() + at + length, &payload, 4);
    at += static_cast<std::size_t>(length) + 4;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<unsigned char> bytes(data, data + size);
  if (!bytes.empty() && !(bytes[0] & 1)) {
    bytes.erase(bytes.begin());
    rewrite_checksums(bytes);
  }
  gs::fuzz::MemoryFile file(bytes.data(), bytes.size());
  try {
    gs::StreamReader reader(file.path());
    while (auto record = reader.next())
      if (const auto* frame = std::get_if<gs::Frame>(&*record)) frame->validate();
  } catch (const gs::InputError&) {
  }
  return 0;
}
