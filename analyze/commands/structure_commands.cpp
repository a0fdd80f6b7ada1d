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
#include "options.hpp"
#include "profile.hpp"
#include "rheology.hpp"
#include "run_parameters.hpp"
#include "run_input.hpp"
#include "statistics.hpp"
#include "tessellation.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

namespace {

Json estimate_json(const std::vector<double>& series) {
  const Estimate e = block_average(series);
  return Json().number("mean", e.mean).number("error", e.error);
}

double fraction_true(const std::vector<bool>& flags) {
  if (flags.empty()) return NAN;
  return double(std::count(flags.begin(), flags.end(), true)) / double(flags.size());
}

/// Histogram of positive values on bins whose edges grow by a factor 2 from `first`.
void log_histogram(const std::vector<double>& values, double first, double per,
                   std::vector<double>& edges, std::vector<double>& counts) {
  edges = {first};
  counts.clear();
  const double top = values.empty() ? first : *std::max_element(values.begin(), values.end());
  while (edges.back() <= top) edges.push_back(2 * edges.back());
  if (edges.size() < 2) edges.push_back(2 * first);
  counts.assign(edges.size() - 1, 0.0);
  for (double v : values) {
    if (v < first) continue;
    const auto k = std::upper_bound(edges.begin(), edges.end(), v) - edges.begin() - 1;
    counts[std::min<std::size_t>(k, counts.size() - 1)] += 1.0 / per;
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
  const double start = analysis_start(input, vm.count("from-strain") > 0, from_strain).strain;
  const bool voids = !vm.count("no-voids");
  ContactClusters clusters(rule, duration, static_cast<std::size_t>(tracked));
  VoidRegions regions(threshold);
  const unsigned workers = worker_count(threads);
  TessellationPool pool(margin, workers);
  auto reader = open_reader(input);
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
  const auto& frames = clusters.frames();
  if (clusters.frames_without_history() > 0)
    std::cerr << "gs-analyze: note: " << reader->source() << ": left out the first "
              << clusters.frames_without_history() << " frame(s) analysed, less than --duration "
              << duration << " after the run's first frame (their lasting bonds are unknown)\n";
  if (frames.empty()) throw InputError(reader->source() + ": no frame at strain >= " + show(start) +
                                       (clusters.frames_without_history() ? " with a --duration of history before it" : ""));
  std::vector<double> size, largest, spanning, count;
  std::vector<bool> px, py;
  for (const auto& f : frames) {
    size.push_back(f.mass_weighted_size);
    largest.push_back(f.largest_fraction);
    spanning.push_back(f.percolating_fraction);
    count.push_back(double(f.clusters));
    px.push_back(f.percolates_x);
    py.push_back(f.percolates_y);
  }
  const double per = double(frames.size());
  std::vector<double> sizes, per_frame;
  const auto& histogram = clusters.size_histogram();
  for (std::size_t s = 1; s < histogram.size(); ++s)
    if (histogram[s] > 0) {
      sizes.push_back(double(s));
      per_frame.push_back(histogram[s] / per);
    }
  const auto& life = clusters.lifetimes();
  const Json lifetime =
      Json()
          .integer("tracked_size", static_cast<long long>(tracked))
          .integer("completed", static_cast<long long>(life.completed))
          .integer("censored", static_cast<long long>(life.censored))
          .number("mean", life.mean)
          .number("size_weighted_mean", life.size_weighted_mean)
          .number("longest", life.longest)
          .number("survival_per_frame", life.survival_per_frame)
          .number("frame_interval", frames.size() > 1 ? (frames.back().strain - frames.front().strain) / (per - 1) : NAN);
  Json out;
  out.text("source", reader->source())
      .text("bond_rule", bond_rule_name(rule))
      .number("duration", rule == BondRule::lasting ? duration : NAN)
      .number("from_strain", frames.front().strain)
      .number("to_strain", frames.back().strain)
      .number("frames", per)
      .integer("frames_without_history", static_cast<long long>(clusters.frames_without_history()))
      .object("mass_weighted_size", estimate_json(size))
      .object("largest_fraction", estimate_json(largest))
      .object("clusters_per_frame", estimate_json(count))
      .object("percolating_mass_fraction", estimate_json(spanning))
      .number("percolates_x", fraction_true(px))
      .number("percolates_y", fraction_true(py))
      .object("size_distribution", Json().array("size", sizes).array("clusters_per_frame", per_frame))
      .object("lifetime", lifetime)
      .array("strain", [&] { std::vector<double> v; for (const auto& f : frames) v.push_back(f.strain); return v; }())
      .array("largest_fraction_per_frame", largest)
      .array("mass_weighted_size_per_frame", size);
  std::vector<double> void_fraction, void_largest, void_count;
  std::vector<bool> vx, vy;
  std::vector<double> edges, counts;
  if (voids) {
    for (const auto& f : regions.frames()) {
      void_fraction.push_back(f.void_fraction);
      void_largest.push_back(f.largest_area);
      void_count.push_back(double(f.voids));
      vx.push_back(f.spans_x);
      vy.push_back(f.spans_y);
    }
    log_histogram(regions.areas(), 0.125, per, edges, counts);
    out.object("voids", Json()
                         .number("threshold", threshold)
                         .object("void_fraction", estimate_json(void_fraction))
                         .object("largest_area", estimate_json(void_largest))
                         .object("voids_per_frame", estimate_json(void_count))
                         .number("spans_x", fraction_true(vx))
                         .number("spans_y", fraction_true(vy))
                         .object("area_distribution", Json().array("edges", edges).array("voids_per_frame", counts))
                         .array("void_fraction_per_frame", void_fraction));
  }
  if (vm.count("labels")) {
    auto as_doubles = [](const std::vector<std::uint32_t>& v) {
      std::vector<double> d;
      for (auto x : v) d.push_back(x == UINT32_MAX ? -1.0 : double(x));
      return d;
    };
    std::vector<double> spans;
    for (auto l : clusters.labels()) {
      const auto& c = clusters.components()[l];
      spans.push_back(c.spans_x || c.spans_y ? 1.0 : 0.0);
    }
    Json last;
    last.number("strain", frames.back().strain).array("cluster", as_doubles(clusters.labels()))
        .array("cluster_spans", spans);
    if (voids) last.array("void", as_doubles(regions.labels()));
    out.object("last_frame", last);
  }
  if (vm.count("json")) {
    std::cout << out.str() << "\n";
    return exit_ok;
  }
  const Estimate s = block_average(size), l = block_average(largest);
  std::cout << std::setprecision(5) << "source                 " << reader->source() << "\n"
            << "bond rule              " << bond_rule_name(rule) << "\n"
            << "frames                 " << frames.size() << " (strain " << frames.front().strain
            << " .. " << frames.back().strain << ")\n"
            << "mass-weighted size     " << s.mean << " ± " << s.error << " grains\n"
            << "largest cluster        " << l.mean << " ± " << l.error << " of N\n"
            << "percolates in x / y    " << fraction_true(px) << " / " << fraction_true(py)
            << " of the frames\n"
            << "lifetime (>= " << tracked << " grains) " << life.mean << " strain mean, "
            << life.size_weighted_mean << " size-weighted (" << life.completed << " completed, "
            << life.censored << " censored)\n";
  if (voids) {
    const Estimate v = block_average(void_fraction), a = block_average(void_largest);
    std::cout << "void fraction          " << v.mean << " ± " << v.error << " (nu_i < " << threshold << ")\n"
              << "largest void           " << a.mean << " ± " << a.error << " d^2\n"
              << "void spans x / y       " << fraction_true(vx) << " / " << fraction_true(vy)
              << " of the frames\n";
  }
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
  const double start = analysis_start(input, vm.count("from-strain") > 0, from_strain).strain;
  auto reader = open_reader(input);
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
  if (vm.count("json")) {
    std::vector<double> from, to, lambda, loosest;
    for (const auto& w : flow.windows()) {
      from.push_back(w.from_strain);
      to.push_back(w.to_strain);
      lambda.push_back(w.localisation);
      loosest.push_back(w.loosest_ratio);
    }
    std::cout << Json()
                     .text("source", reader->source())
                     .integer("frames", static_cast<long long>(flow.frames()))
                     .number("from_strain", start)
                     .number("shear_rate", rate)
                     .integer("bins", static_cast<long long>(flow.bins()))
                     .array("s", flow.centres())
                     .array("v_x", flow.velocity())
                     .array("solid_fraction", flow.solid_fraction())
                     .array("sigma_xy", flow.shear_stress())
                     .array("sigma_yy", flow.normal_stress())
                     .array("local_shear_rate", flow.shear_rate())
                     .object("windows", Json()
                                            .array("from_strain", from)
                                            .array("to_strain", to)
                                            .array("localisation", lambda)
                                            .array("loosest_ratio", loosest))
                     .number("localisation", flow.localisation())
                     .number("loosest_ratio", flow.loosest_ratio())
                     .number("banded_fraction", flow.banded_fraction())
                     .number("fractured_fraction", flow.fractured_fraction())
                     .text("state", flow.state())
                     .text("verdict", flow.verdict())
                     .str()
              << "\n";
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
