// Option parsing shared by the gs-analyze subcommands.
#pragma once

#include <unistd.h>

#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "archive.hpp"
#include "json.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

namespace po = boost::program_options;

/// Parses argv against the options and positionals; prints usage and returns false on --help.
inline bool parse(int argc, char** argv, const std::string& usage, po::options_description& options,
                  const po::positional_options_description& positional, po::variables_map& vm) {
  options.add_options()("help,h", "show this help and exit");
  po::store(po::command_line_parser(argc, argv).options(options).positional(positional).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: " << usage << "\n\n" << options << "\n";
    return false;
  }
  po::notify(vm);
  return true;
}



/// A progress bar on stderr for the commands that go through a run's frames, drawn only for a
/// person watching (stderr a terminal), at most twice a second: frames done, of how many when
/// the reader knows (an archive), their rate and the time left.
class FrameProgress {
 public:
  explicit FrameProgress(const TrajectoryReader& reader)
      : m_enabled(isatty(STDERR_FILENO) == 1), m_start(std::chrono::steady_clock::now()), m_last(m_start) {
    if (const auto* archive = dynamic_cast<const ArchiveReader*>(&reader)) m_total = archive->frame_count();
  }
  ~FrameProgress() {
    if (m_enabled && m_drawn) std::fprintf(stderr, "\n");
  }
  /// Counts a record that is a frame; redraws when due.
  void tick(const Record& record) {
    if (!m_enabled || !std::holds_alternative<Frame>(record)) return;
    ++m_done;
    const auto now = std::chrono::steady_clock::now();
    if (now - m_last < std::chrono::milliseconds(500) && m_done != m_total) return;
    m_last = now;
    m_drawn = true;
    const double seconds = std::chrono::duration<double>(now - m_start).count();
    const double rate = seconds > 0 ? double(m_done) / seconds : 0.0;
    if (m_total > 0) {
      const int width = 30, filled = static_cast<int>(width * std::min(1.0, double(m_done) / double(m_total)));
      std::fprintf(stderr, "\r[%s%s] frame %zu/%zu  %.0f frames/s  %.0f s left   ", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), m_done, m_total, rate,
                   rate > 0 ? double(m_total - m_done) / rate : 0.0);
      if (m_done == m_total) {
        std::fprintf(stderr, "\n");
        m_drawn = false;
      }
    } else {
      std::fprintf(stderr, "\rframe %zu  %.0f frames/s   ", m_done, rate);
    }
  }

 private:
  bool m_enabled, m_drawn = false;
  std::size_t m_done = 0, m_total = 0;
  std::chrono::steady_clock::time_point m_start, m_last;
};

/// Reports a damaged tail on stderr; the complete records before it were processed.
inline void report_tail(const TrajectoryReader& reader) {
  if (!reader.problem().empty())
    std::cerr << "gs-analyze: warning: " << reader.source() << ": " << reader.problem()
              << "; kept every complete record before it\n";
}

}  // namespace gs::analyze
