// Option parsing shared by the gs-analyze subcommands.
#pragma once

#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>
#include <string>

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



/// Reports a damaged tail on stderr; the complete records before it were processed.
inline void report_tail(const TrajectoryReader& reader) {
  if (!reader.problem().empty())
    std::cerr << "gs-analyze: warning: " << reader.source() << ": " << reader.problem()
              << "; kept every complete record before it\n";
}

}  // namespace gs::analyze
