// gs-analyze: the analysis suite. Dispatches to one subcommand per analysis.
#include <cstring>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "commands.hpp"
#include "error.hpp"
#include "version.hpp"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

constexpr Command commands[] = {
    {"info", gs::analyze::info, "summarise a trajectory (frames, grains, ranges, parameters)"},
    {"pack", gs::analyze::pack, "pack a stream into an HDF5/H5MD archive"},
    {"cat", gs::analyze::cat, "write frames of an archive or stream as a stream"},
    {"export", gs::analyze::export_frames, "export frames as a LAMMPS dump or extended XYZ"},
    {"import", gs::analyze::import_run, "import a LAMMPS dump (and its contacts) as a run"},
    {"rheology", gs::analyze::rheology, "steady-state averages of nu, sigma, mu*, z with error bars"},
    {"laws", gs::analyze::laws, "fit the dilatancy and friction laws per eta across runs"},
    {"tessellate", gs::analyze::tessellate, "radical tessellation: cell areas and local nu_i"},
    {"correlate", gs::analyze::correlate, "autocorrelation F(R) of the nu field and L_c"},
    {"persistence", gs::analyze::persistence, "contact persistence P(D) and D_p"},
    {"clusters", gs::analyze::clusters, "clusters of the contact network and voids, percolation, lifetimes"},
    {"fields", gs::analyze::fields, "coarse-grained maps of nu, velocity and stress (Goldhirsch's kernels)"},
    {"motion", gs::analyze::motion, "mean-square displacement, D_yy and D2min from unwrapped centres"},
    {"profile", gs::analyze::profile, "profiles across the cell and the flow state (homogeneous, band, fracture)"},
    {"network", gs::analyze::network, "the contact network behind the stress: stress parts, anisotropies, forces, friction, g(r)"},
    {"all", gs::analyze::all, "every per-run analysis of a campaign in one read of the run"},
};

void usage(std::ostream& out) {
  out << "usage: gs-analyze COMMAND [options]   (gs-analyze COMMAND --help for details)\n\n"
         "commands:\n";
  for (const auto& c : commands) out << "  " << c.name << std::string(12 - std::strlen(c.name), ' ') << c.summary << "\n";
  out << "\n  --version   print the version\n\nA RUN is an archive (*.h5) or a stream file; '-' reads a stream from stdin.\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(std::cerr);
    return gs::exit_usage;
  }
  const std::string name = argv[1];
  // Through run_command, as every other output: a help that cannot reach stdout (a full
  // disk, a closed pipe) is a failure, not a success.
  if (name == "--help" || name == "-h" || name == "help")
    return gs::run_command("gs-analyze", [] {
      usage(std::cout);
      return gs::exit_ok;
    });
  if (name == "--version")
    return gs::run_command("gs-analyze", [] {
      std::cout << "gs-analyze (granshear) " << gs::granshear_version << "\n";
      return gs::exit_ok;
    });
  for (const auto& c : commands)
    if (name == c.name)
      return gs::run_command("gs-analyze " + name, [&] { return c.run(argc - 1, argv + 1); });
  std::cerr << "gs-analyze: unknown command '" << name << "' (see gs-analyze --help)\n";
  return gs::exit_usage;
}
