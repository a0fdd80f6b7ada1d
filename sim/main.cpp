// gs-sim: plane shear of cohesive polydisperse disks at imposed pressure and shear rate. This
// file only parses the command line, calls the run driver and names the flags in errors.
#include <omp.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <sstream>
#include <set>
#include <iostream>
#include <map>
#include <optional>

#include "cli.hpp"
#include "error.hpp"
#include "run_driver.hpp"
#include "version.hpp"

namespace po = boost::program_options;
using namespace gs;

namespace {

/// The run parameters' options, made from their table: every value is kept as text and set
/// through the table, so the help shows defaults as /parameters stores them.
po::options_description parameter_options(std::map<std::string, std::string>& given) {
  po::options_description o("run parameters (also accepted in --config files, same keys)");
  const RunParameters defaults;
  for (const ParameterRow& row : run_parameter_table()) {
    std::string name = flag_of(row.key);
    if (row.short_flag) name += std::string(",") + row.short_flag;
    const std::string key(row.key);
    auto* value = po::value<std::string>()->default_value(text_of(row, defaults))->notifier(
        [&given, key](const std::string& text) { given[key] = text; });
    o.add_options()(name.c_str(), value, std::string(row.help).c_str());
  }
  return o;
}

/// An INI file as the option parser reads it: keys may be written as the long options
/// (inertial-number) or as an archive's /parameters stores them (inertial_number), so that a
/// run's own parameters replay (`gs-analyze info RUN --config`). The keys /parameters holds to
/// describe a run rather than set it are skipped; those derived from the parameters
/// (collision_time, time_step_absolute) go to `derived`, for the run to check against its own;
/// `init` goes there too, for the run to start from (unless --init or --resume says otherwise).
std::string normalised_config(std::istream& in, Parameters& derived) {
  static const std::set<std::string> described = {"version", "command_line", "threads", "author"};
  static const std::set<std::string> derived_keys = {"collision_time", "time_step_absolute"};
  std::string out, line;
  while (std::getline(in, line)) {
    const auto equals = line.find('=');
    const auto start = line.find_first_not_of(" \t");
    if (equals == std::string::npos || start == std::string::npos || line[start] == '#' || line[start] == ';' ||
        line[start] == '[') {
      out += line + "\n";
      continue;
    }
    std::string key = line.substr(start, equals - start);
    key.erase(key.find_last_not_of(" \t") + 1);
    if (described.count(key)) continue;
    if (derived_keys.count(key) || key == "init") {
      std::string value = line.substr(equals + 1);
      value.erase(0, value.find_first_not_of(" \t"));
      value.erase(value.find_last_not_of(" \t\r") + 1);
      derived[key] = value;
      continue;
    }
    std::replace(key.begin(), key.end(), '_', '-');
    out += key + " =" + line.substr(equals + 1) + "\n";
  }
  return out;
}

std::string join_command_line(int argc, char** argv) {
  std::string s;
  for (int k = 0; k < argc; ++k) s += (k ? " " : "") + std::string(argv[k]);
  return s;
}

std::optional<sim::RunRequest> parse(int argc, char** argv, int& threads) {
  sim::RunRequest r;
  std::string config;
  po::options_description run("run control");
  run.add_options()
    ("help,h", "show this help and exit")
    ("version", "print the version and exit")
    ("output,o", po::value(&r.output)->required(), "trajectory: *.h5 archive, other names a stream, '-' a stream on stdout")
    ("config", po::value(&config), "read parameters from an INI file (keys as the long options, or as an archive's /parameters stores them: gs-analyze info RUN --config)")
    ("threads", po::value(&threads)->default_value(0), "OpenMP threads (0: OMP_NUM_THREADS or all cores)")
    ("init", po::value(&r.init), "start from FILE[:FRAME] of a trajectory (default: its last frame)")
    ("resume", "continue a killed run from the checkpoint beside --output")
    ("force", "start a new run over a killed run's checkpoint and journal (they are lost)")
    ("summary", po::value(&r.summary), "write a JSON summary of the run to this file")
    ("quiet,q", "no progress bar");
  std::map<std::string, std::string> given;
  auto parameters = parameter_options(given);
  po::options_description all;
  all.add(run).add(parameters);
  po::variables_map vm;
  // No positional arguments: a stray word is a mistake to report, not to ignore.
  po::store(po::command_line_parser(argc, argv).options(all).positional({}).run(), vm);
  if (vm.count("version")) {
    std::cout << "gs-sim (granshear) " << granshear_version << "\n";
    return std::nullopt;
  }
  if (vm.count("help")) {
    std::cout << "usage: gs-sim [options] -o OUTPUT\n\n"
                 "Simulates plane shear of polydisperse cohesive disks in a Lees-Edwards cell at\n"
                 "imposed pressure P and shear rate (units d = m = P = 1), writing configurations,\n"
                 "contact lists and observables.\n\n"
              << run << "\n" << parameters << "\n";
    return std::nullopt;
  }
  if (vm.count("config")) {
    const std::string path = vm["config"].as<std::string>();
    std::ifstream file(path);
    if (!file || std::filesystem::is_directory(path))
      throw InputError("cannot read --config file " + path + ": " +
                       (std::filesystem::is_directory(path) ? "a directory" : std::strerror(errno)));
    try {
      std::istringstream normalised(normalised_config(file, r.derived));
      r.config = path;
      po::store(po::parse_config_file(normalised, parameters), vm);
    } catch (const po::error& e) {
      throw UsageError("--config " + path + ": " + e.what());
    }
  }
  po::notify(vm);
  for (const ParameterRow& row : run_parameter_table())
    set_from_text(row, r.parameters, given.at(std::string(row.key)));
  // The bar is for a person watching: drawn when stderr is a terminal and -q is absent.
  r.progress = !vm.count("quiet") && isatty(STDERR_FILENO) == 1;
  r.resume = vm.count("resume") > 0;
  r.force = vm.count("force") > 0;
  if (r.resume && !r.init.empty()) throw UsageError("--init cannot change a resumed run");
  // A config's init (as /parameters records it): the start, unless --init gives another; a
  // resumed run continues from its checkpoint whatever the file says.
  if (const auto it = r.derived.find("init"); it != r.derived.end()) {
    if (r.init.empty() && !r.resume && it->second != gs::sim::no_init) {
      if (it->second.empty()) throw UsageError("--config " + r.config + ": init is empty");
      r.init = it->second;
    }
    r.derived.erase(it);
  }
  if (r.resume && r.force) throw UsageError("--resume and --force exclude each other");
  // What the command line set explicitly: a resumed run checks it against the parameters it
  // began with, a run from --init against the frame it starts from.
  for (const ParameterRow& row : run_parameter_table())
    if (!vm[flag_of(row.key)].defaulted()) r.given[std::string(row.key)] = given.at(std::string(row.key));
  if (!r.resume) r.parameters.validate();
  if (threads < 0) throw UsageError("--threads must be >= 0; got " + std::to_string(threads));
  return r;
}

int run(int argc, char** argv) {
  int threads = 0;
  try {
    auto request = parse(argc, argv, threads);
    if (!request) return exit_ok;
    if (threads > 0) omp_set_num_threads(threads);
    request->provenance = {{"version", granshear_version},
                           {"command_line", join_command_line(argc, argv)},
                           {"threads", std::to_string(threads > 0 ? threads : omp_get_max_threads())}};
    sim::run(*request);
  } catch (const ParameterError& e) {
    // The engine speaks of the physics; here it becomes the flag that sets it.
    throw UsageError("--" + flag_of(e.key()) + ": " + e.what());
  }
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) { return run_command("gs-sim", [&] { return run(argc, argv); }); }
