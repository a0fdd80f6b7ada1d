// Command-line plumbing shared by gs-sim and gs-analyze: exit codes and error reporting.
#pragma once

#include <functional>
#include <string>

namespace gs {

inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;  ///< bad input data, I/O failure, diverged run
inline constexpr int exit_usage = 2;    ///< malformed command line or parameter

/// Keeps freed heap memory in the process (run_command does it): per-frame work would
/// otherwise return and re-fault megabytes of heap on every frame (lib/cli.cpp).
void keep_freed_memory();

/// Runs body, turning exceptions into one line on stderr ("program: message") and the exit
/// code of the README: UsageError and option-parsing errors → 2, everything else → 1.
int run_command(const std::string& program, const std::function<int()>& body);

/// Parses a frame range "A:B" or "A:B:S" (half-open, either end optional, negative counts from
/// the end; S > 0 keeps every S-th frame from A on) into [first, last) and stride for a
/// trajectory of `count` frames. Throws UsageError.
void parse_range(const std::string& text, long count, long& first, long& last, long& stride);
inline void parse_range(const std::string& text, long count, long& first, long& last) {
  long stride = 1;
  parse_range(text, count, first, last, stride);
}

}  // namespace gs
