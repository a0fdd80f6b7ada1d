// gs-analyze clusters and profile: the structure of a flow (docs/structure.md).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "cli.hpp"
#include "clusters.hpp"
#include "commands.hpp"
#include "error.hpp"
#include "frame_pipeline.hpp"
#include "json.hpp"
#include "reports.hpp"
#include "options.hpp"
#include "profile.hpp"
#include "rheology.hpp"
#include "run.hpp"
#include "run_input.hpp"
#include "statistics.hpp"
#include "tessellation.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

namespace {

void print_clusters(const std::string& source, const ContactClusters& clusters, const ClusterSummary& s,
                    const VoidRegions* regions) {
  const ClusterLifetimes& life = s.lifetime;
  std::cout << std::setprecision(5) << "source                 " << source << "\n"
            << "bond rule              " << bond_rule_name(clusters.rule()) << "\n"
            << "frames                 " << s.frames << " (strain " << s.from_strain << " .. " << s.to_strain << ")\n"
            << "mass-weighted size     " << s.mass_weighted_size.mean << " ± " << s.mass_weighted_size.error
            << " grains\n"
            << "largest cluster        " << s.largest_fraction.mean << " ± " << s.largest_fraction.error << " of N\n"
            << "percolates in x / y    " << s.percolates_x << " / " << s.percolates_y << " of the frames\n"
            << "lifetime (>= " << clusters.tracked_size() << " grains) " << life.mean << " strain mean, "
            << life.size_weighted_mean << " size-weighted (" << life.completed << " completed, " << life.censored
            << " censored)\n";
  if (regions) {
    const VoidSummary v = regions->summary();
    std::cout << "void fraction          " << v.void_fraction.mean << " ± " << v.void_fraction.error << " (nu_i < "
              << v.threshold << ")\n"
              << "largest void           " << v.largest_area.mean << " ± " << v.largest_area.error << " d^2\n"
              << "void spans x / y       " << v.spans_x << " / " << v.spans_y << " of the frames\n";
  }
}

}  // namespace

int clusters(int argc, char** argv) {
  po::options_description options("options");
  std::string input, rule_name = "contact";
  double duration = 1.0, threshold = 0.5, from_strain = 0.0, margin = 0.0;
  long tracked = 10;
  long threads = 0;
  options.add_options()("input", po::value(&input)->required(), "archive or stream ('-' = stdin)")(
      "bond", po::value(&rule_name)->default_value("contact"),
      "bond rule: contact (every contact), tensile (f_n < 0) or lasting (present over --duration)")(
      "duration", po::value(&duration)->default_value(1.0), "strain a contact must last to bond (--bond lasting)")(
      "tracked-size", po::value(&tracked)->default_value(10), "smallest cluster whose lifetime is followed, in grains")(
      "void-threshold", po::value(&threshold)->default_value(0.5), "a void cell has local nu_i below this")(
      "no-voids", "skip the voids (no tessellation)")(
      "margin", po::value(&margin), "tessellation image margin, in d (0: automatic)")(
      "from-strain", po::value(&from_strain),
      "use only frames at this strain or later (default: the steady state rheology detects; a stream on stdin: all)")(
      "labels", "add the last frame's cluster and void of every grain to the JSON")(
      "threads", po::value(&threads)->default_value(0), "frames analysed at once (0: every core)")(
      "json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze clusters RUN [--bond contact|tensile|lasting] [--json]\n\n"
                         "Clusters as connected components of the contact network and voids as "
                         "connected regions of loose power cells, per frame and averaged: size "
                         "distribution, mass-weighted mean size, largest cluster, percolation "
                         "through the Lees-Edwards cell in x and y, cluster lifetimes; void "
                         "fraction, void areas, void layers spanning the cell.",
             options, positional, vm))
    return exit_ok;
  const BondRule rule = parse_bond_rule(rule_name);
  if (tracked < 2 || tracked > (1L << 31))
    throw UsageError("--tracked-size must be a number of grains in [2, 2^31]; got " + std::to_string(tracked));
  FrameInput run(input, vm.count("from-strain") > 0, from_strain);
  const double start = run.start().strain;
  const bool voids = !vm.count("no-voids");
  ContactClusters clusters(rule, duration, static_cast<std::size_t>(tracked));
  VoidRegions regions(threshold);
  const unsigned workers = worker_count(threads);
  TessellationPool pool(margin, workers);
  TrajectoryReader* reader = run.reader();
  // The networks and the voids (a tessellation each) in parallel; what follows clusters from
  // frame to frame (their lifetimes, lasting bonds), in order.
  struct Found {
    std::optional<PeriodicComponents> network;
    std::optional<VoidRegions::Found> voids;
  };
  FrameProgress progress(*reader);
  map_frames<Found>(
      *reader, workers,
      [&](Frame& frame, unsigned worker) {
        Found found{clusters.network(frame), std::nullopt};
        if (voids) found.voids = regions.find(frame, pool.compute(frame, worker));
        return found;
      },
      [&](Record& record, std::optional<Found>& found) {
        progress.tick(record);
        if (!found) {
          // A frame before the start: history for the lasting bonds.
          if (const auto* frame = std::get_if<Frame>(&record)) clusters.prime(*frame);
          return;
        }
        if (clusters.add(std::get<Frame>(record), std::move(found->network)) && found->voids)
          regions.add(std::move(*found->voids));
      },
      [&](const Frame& frame) { return frame.strain >= start; });
  report_tail(*reader);
  clusters.finish();
  if (clusters.frames_without_history() > 0)
    std::cerr << "gs-analyze: note: " << reader->source() << ": left out the first "
              << clusters.frames_without_history() << " frame(s) analysed, less than --duration "
              << duration << " after the run's first frame (their lasting bonds are unknown)\n";
  if (clusters.frames().empty())
    throw InputError(reader->source() + ": no frame at strain >= " + show(start) +
                     (clusters.frames_without_history() ? " with a --duration of history before it" : ""));
  const ClusterSummary summary = clusters.summary();
  run.say_start();
  std::cerr << no_plateau_warning(reader->source(), "clusters", summary.without_plateau());
  const VoidRegions* found_voids = voids ? &regions : nullptr;
  if (vm.count("json"))
    std::cout << clusters_json(reader->source(), clusters, summary, found_voids, vm.count("labels") > 0).str() << "\n";
  else
    print_clusters(reader->source(), clusters, summary, found_voids);
  return exit_ok;
}

int profile(int argc, char** argv) {
  po::options_description options("options");
  std::string input;
  double from_strain = 0.0, rate = 0.0;
  long bins = 0;
  FlowProfile::Options o;
  options.add_options()("input", po::value(&input)->required(), "archive or stream ('-' = stdin)")(
      "bins", po::value(&bins)->default_value(0), "bins across the cell (0: about 4 d each; each at least 1 d)")(
      "window", po::value(&o.window)->default_value(2.0), "strain of each verdict window")(
      "localised-above", po::value(&o.localised_above)->default_value(0.5),
      "localisation index (RMS of local/imposed shear rate - 1) of a banded window")(
      "fractured-below", po::value(&o.fractured_below)->default_value(0.6),
      "loosest layer's nu over the mean nu of a fractured window")(
      "shear-rate", po::value(&rate), "imposed shear rate (default: from the run's parameters)")(
      "from-strain", po::value(&from_strain),
      "use only frames at this strain or later (default: the steady state rheology detects; a stream on stdin: all)")(
      "json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze profile RUN [--bins B] [--json]\n\nProfiles across the cell "
                         "(bins of y/H): v_x, nu, sigma_xy, sigma_yy and the local shear rate, and "
                         "the flow's state: homogeneous, localised (a shear band) or fractured "
                         "(a loose layer along the whole cell).",
             options, positional, vm))
    return exit_ok;
  if (bins < 0 || bins > 1000000) throw UsageError("--bins must be in [0, 10^6] (0: automatic); got " + std::to_string(bins));
  o.bins = static_cast<std::size_t>(bins);
  FrameInput run(input, vm.count("from-strain") > 0, from_strain);
  const double start = run.start().strain;
  TrajectoryReader* reader = run.reader();
  if (!vm.count("shear-rate")) {
    rate = shear_rate_of(reader->parameters());
    if (!std::isfinite(rate))
      throw InputError(reader->source() + ": its parameters give no inertial_number; pass --shear-rate");
  }
  FlowProfile flow(rate, o);
  while (auto record = reader->next()) {
    const auto* frame = std::get_if<Frame>(&*record);
    if (frame && frame->strain >= start) flow.add(*frame);
  }
  report_tail(*reader);
  if (flow.frames() == 0) throw InputError(reader->source() + ": no frame at strain >= " + show(start));
  flow.finish();
  run.say_start();
  if (vm.count("json")) {
    std::cout << profile_json(reader->source(), flow, start, rate).str() << "\n";
    return exit_ok;
  }
  std::cout << "# " << reader->source() << ": " << flow.frames() << " frames, " << flow.bins()
            << " bins\n# " << flow.verdict() << "\n# s v_x/(rate H) nu sigma_xy sigma_yy local_rate/rate\n"
            << std::setprecision(6);
  const auto s = flow.centres();
  for (std::size_t b = 0; b < flow.bins(); ++b)
    std::cout << s[b] << " " << flow.velocity()[b] << " " << flow.solid_fraction()[b] << " "
              << flow.shear_stress()[b] << " " << flow.normal_stress()[b] << " "
              << flow.shear_rate()[b] << "\n";
  return exit_ok;
}

}  // namespace gs::analyze
