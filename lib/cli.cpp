#include "cli.hpp"

#include <boost/program_options/errors.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>

#include "error.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace gs {

/// Keeps freed heap memory in the process. Per-frame work (a CGAL triangulation built and
/// cleared for every frame, HDF5's buffers) frees a few megabytes at the top of the heap;
/// glibc's default trims the heap whenever more than 128 KiB are free there and then grows it
/// again for the next frame, thousands of brk calls per frame, each re-faulting zeroed pages.
/// Measured on `gs-analyze tessellate` (1000 grains, 20 frames): 8.4 s, 86 % of it in the
/// kernel, against 0.25 s with these settings. Peak memory is unchanged.
void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 16 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
#endif
}

namespace {


}  // namespace

int run_command(const std::string& program, const std::function<int()>& body) {
  keep_freed_memory();
  try {
    const int code = body();
    // A report that did not reach its reader (a full disk behind stdout) is a failure, not a
    // success with nothing written.
    errno = 0;
    std::cout.flush();
    if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout))
      throw InputError(std::string("cannot write standard output: ") +
                       (errno ? std::strerror(errno) : "write failed"));
    return code;
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << " (see --help)\n";
    return exit_usage;
  } catch (const boost::program_options::error& e) {
    std::cerr << program << ": " << e.what() << " (see --help)\n";
    return exit_usage;
  } catch (const std::bad_alloc&) {
    std::cerr << program << ": out of memory\n";
    return exit_failure;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return exit_failure;
  }
}

void parse_range(const std::string& text, long count, long& first, long& last, long& stride) {
  first = 0;
  last = count;
  stride = 1;
  if (text.empty()) return;
  std::string range = text;
  if (const auto second = text.find(':', text.find(':') + 1);
      text.find(':') != std::string::npos && second != std::string::npos) {
    range = text.substr(0, second);
    const std::string step = text.substr(second + 1);
    std::size_t used = 0;
    try {
      stride = step.empty() ? 1 : std::stol(step, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if ((!step.empty() && used != step.size()) || stride <= 0)
      throw UsageError("bad frame stride in '" + text + "'; expected A:B:S with S > 0");
  }
  const auto colon = range.find(':');
  auto number = [&](const std::string& s, long fallback) {
    if (s.empty()) return fallback;
    std::size_t used = 0;
    long value = 0;
    try {
      value = std::stol(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size()) throw UsageError("bad frame range '" + text + "'; expected A:B[:S]");
    return value < 0 ? count + value : value;
  };
  if (colon == std::string::npos) {
    first = number(range, 0);
    last = first + 1;
  } else {
    first = number(range.substr(0, colon), 0);
    last = number(range.substr(colon + 1), count);
  }
  first = std::max(0L, std::min(first, count));
  last = std::max(first, std::min(last, count));
}

}  // namespace gs
