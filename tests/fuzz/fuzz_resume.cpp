// Fuzz target: gs-sim --resume with the input as the journal, beside a fixed checkpoint
// (tests/fuzz/resume/run.gs.checkpoint: a 24-grain run to strain 3, killed at strain 1.75 after
// its checkpoint at 1.5; its journal as it was killed is corpus/resume/killed.gs; remade by
// tests/fuzz/resume/make_fixture.sh). A resume is
// either refused, with the checkpoint and the journal left byte for byte as they were and
// nothing else written, or it gives exactly the stream that the run's own journal resumes to.
// Anything else (another stream, a crash, an error that is not a refusal) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "error.hpp"
#include "run_driver.hpp"

namespace {

namespace fs = std::filesystem;

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void put(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) std::abort();
}

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_resume: %s\n", what.c_str());
  std::abort();
}

/// This process's directory on a memory file system, removed again at its end.
struct Place {
  fs::path dir;
  Place() {
    const fs::path root = fs::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    dir = root / ("gs-fuzz-resume-" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~Place() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

const fs::path& place() {
  static const Place p;
  return p.dir;
}

const std::string& fixture_checkpoint() {
  static const std::string bytes = contents(GS_FUZZ_RESUME_CHECKPOINT);
  if (bytes.empty()) finding("no fixture checkpoint " GS_FUZZ_RESUME_CHECKPOINT);
  return bytes;
}

/// Resumes with `journal` beside the fixture's checkpoint: the output it finished, or nothing
/// and `refused` set when the resume was refused (after checking what a refusal must keep).
std::string resume(const std::string& journal, bool& refused) {
  const fs::path output = place() / "run.gs", checkpoint = place() / "run.gs.checkpoint";
  for (const auto& entry : fs::directory_iterator(place())) fs::remove_all(entry.path());
  put(checkpoint, fixture_checkpoint());
  put(output, journal);
  gs::sim::RunRequest request;
  request.output = output.string();
  request.resume = true;
  refused = false;
  try {
    gs::sim::run(request);
  } catch (const gs::InputError&) {
    refused = true;
  }
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(place())) ++files;
  if (refused) {
    if (contents(checkpoint) != fixture_checkpoint()) finding("a refused resume changed the checkpoint");
    if (contents(output) != journal) finding("a refused resume changed the journal");
    if (files != 2) finding("a refused resume left " + std::to_string(files) + " files, not the two it was given");
    return {};
  }
  if (fs::exists(checkpoint)) finding("a finished resume kept its checkpoint");
  if (files != 1) finding("a finished resume left " + std::to_string(files) + " files, not its output");
  return contents(output);
}

const std::string& reference() {
  static const std::string bytes = [] {
    bool refused = false;
    std::string out = resume(contents(GS_FUZZ_RESUME_JOURNAL), refused);
    if (refused || out.empty()) finding("the fixture's own journal does not resume");
    return out;
  }();
  return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& expected = reference();
  bool refused = false;
  const std::string out = resume(std::string(reinterpret_cast<const char*>(data), size), refused);
  if (!refused && out != expected) finding("an accepted journal resumed to another stream");
  return 0;
}
