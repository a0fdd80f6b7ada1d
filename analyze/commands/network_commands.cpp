// gs-analyze network: the contact network behind the stress (docs/structure.md, "The contact
// network").
#include <cmath>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "cli.hpp"
#include "commands.hpp"
#include "error.hpp"
#include "frame_pipeline.hpp"
#include "json.hpp"
#include "reports.hpp"
#include "network.hpp"
#include "options.hpp"
#include "rheology.hpp"
#include "run.hpp"
#include "run_input.hpp"

namespace gs::analyze {

namespace {

void print_network(const NetworkRun& run, const NetworkAnalysis::Summary& s) {
  auto pm = [](const Estimate& e) {
    std::ostringstream t;
    t << std::setprecision(4) << e.mean << " ± " << std::setprecision(2) << e.error;
    return t.str();
  };
  std::cout << "# " << run.source << ": " << s.frames << " frames, strain " << s.from_strain << " .. "
            << s.to_strain << " (" << run.frames_from << "); friction law " << run.friction_law << "\n"
            << "sigma_yy " << pm(s.pressure) << ", mu* " << pm(s.mu) << "\n"
            << "# part: share of P, share of mu*\n"
            << "kinetic " << pm(s.kinetic_share_p) << ", " << pm(s.kinetic_share_mu) << "\n";
  for (std::size_t k = 0; k < s.part_names.size(); ++k)
    std::cout << s.part_names[k] << " " << pm(s.share_p[k]) << ", " << pm(s.share_mu[k]) << "\n";
  std::cout << std::setprecision(4) << "a_c " << pm(s.a_c) << " at " << s.theta_c << " deg\n"
            << "a_n " << pm(s.a_n) << " at " << s.theta_n << " deg\n"
            << "a_t " << pm(s.a_t) << " at " << s.theta_t << " deg\n"
            << "a_l " << pm(s.a_l) << " at " << s.theta_l << " deg\n"
            << "mu*_sff " << pm(s.mu_sff) << " (error " << pm(s.sff_error) << "); aligned (a_c+a_n+a_t+a_l)/2 "
            << pm(s.mu_sff_aligned) << " (error " << pm(s.sff_aligned_error) << ")\n"
            << "tensile contacts " << pm(s.tensile_fraction) << ", sliding " << pm(s.sliding_fraction)
            << ", unfrictioned " << pm(s.unfrictioned_fraction) << "\n"
            << "rattlers " << pm(s.rattler_fraction) << ", z " << pm(s.coordination) << ", z without rattlers "
            << pm(s.coordination_without_rattlers) << "\n";
}

/// Adds the frames of `reader` from strain `start` on to the analysis, `workers` at once, with
/// g(r) from every rdf_every-th of them; returns the frames without contacts, left out.
std::size_t add_frames(TrajectoryReader& reader, NetworkAnalysis& analysis, double start, unsigned workers) {
  // Which frames get g(r): every rdf_every-th wanted one, chosen in the trajectory's order
  // (wanted runs in order), looked up by step where the frame is computed.
  std::mutex rdf_lock;
  std::set<std::int64_t> rdf_steps;
  std::size_t wanted = 0, without_contacts = 0;
  const std::size_t rdf_every = analysis.options().rdf_every;
  FrameProgress progress(reader);
  map_frames<NetworkFrame>(
      reader, workers,
      [&](Frame& frame, unsigned) {
        bool pair_correlation;
        {
          const std::lock_guard<std::mutex> hold(rdf_lock);
          pair_correlation = rdf_steps.count(frame.step) > 0;
        }
        if (frame.contacts.size() == 0) return NetworkFrame{};  // counted apart, not analysed
        try {
          return analysis.measure(frame, pair_correlation);
        } catch (const InputError& e) {
          throw InputError(reader.source() + ": " + e.what());
        }
      },
      [&](Record& record, std::optional<NetworkFrame>& found) {
        progress.tick(record);
        if (found && found->contacts == 0) ++without_contacts;
        else if (found) analysis.add(std::move(*found));
      },
      [&](const Frame& frame) {
        if (!(frame.strain >= start)) return false;
        const std::lock_guard<std::mutex> hold(rdf_lock);
        if (wanted++ % rdf_every == 0) rdf_steps.insert(frame.step);
        return true;
      });
  return without_contacts;
}

}  // namespace

int network(int argc, char** argv) {
  po::options_description options("options");
  std::string input;
  double from_strain = 0.0, rate = 0.0;
  long threads = 0;
  NetworkAnalysis::Options o;
  options.add_options()("input", po::value(&input)->required(), "archive or stream ('-' = stdin)")(
      "from-strain", po::value(&from_strain),
      "use only frames at this strain or later (default: the steady state rheology detects; a stream on stdin: all)")(
      "shear-rate", po::value(&rate), "imposed shear rate (default: from the run's parameters)")(
      "friction", po::value<double>(), "mu of the mobilisation (default: the run's)")(
      "stiffness", po::value<double>(), "k_n/P of the elastic limit k_n h (default: the run's)")(
      "coulomb-limit", po::value<std::string>(), "elastic (k_n h) or total (max(f_n, 0)); default: the run's")(
      "angle-bins", po::value(&o.angle_bins)->default_value(18), "orientation bins over [0, 180) degrees")(
      "force-bin", po::value(&o.force_bin)->default_value(0.1), "width of the f_n/<f_n> bins")(
      "mobilisation-bins", po::value(&o.mobilisation_bins)->default_value(20), "bins of |f_t|/(mu f_limit) over [0, 1]")(
      "rdf-bin", po::value(&o.rdf_bin)->default_value(0.05), "g(r) bin, d")(
      "rdf-max", po::value(&o.rdf_max)->default_value(5.0), "largest r of g(r), d (0: no g(r))")(
      "rdf-every", po::value(&o.rdf_every)->default_value(10), "g(r) from every K-th frame analysed")(
      "per-frame", "add the per-frame series to the JSON")(
      "threads", po::value(&threads)->default_value(0), "frames analysed at once (0: every core)")(
      "json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze network RUN [--json]\n\nThe contact network behind the "
                         "stress, per frame and over the steady state: the stress split into "
                         "kinetic, normal and tangential, compressive and tensile, strong and "
                         "weak parts with their shares of P and mu*; the anisotropies of the "
                         "contact orientations (a_c), normal and tangential forces (a_n, a_t) "
                         "and branch lengths (a_l), and the stress-force-fabric estimate of "
                         "mu* against the measured one; P(f_n/<f_n>), the friction "
                         "mobilisation and the sliding contacts; rattlers; g(r).",
             options, positional, vm))
    return exit_ok;
  FrameInput run(input, vm.count("from-strain") > 0, from_strain);
  const AnalysisStart start = run.start();
  TrajectoryReader* reader = run.reader();
  if (!vm.count("shear-rate")) {
    rate = shear_rate_of(reader->parameters());
    if (!std::isfinite(rate))
      throw InputError(reader->source() + ": its parameters give no inertial_number; pass --shear-rate");
  }
  std::string limit_basis;
  auto given = [&](const char* flag) {
    return vm.count(flag) ? std::optional<double>(vm[flag].as<double>()) : std::nullopt;
  };
  FrictionLimit limit = friction_limit(reader->parameters(), given("friction"), given("stiffness"),
                                       vm.count("coulomb-limit") ? vm["coulomb-limit"].as<std::string>() : "",
                                       limit_basis);
  const bool normal_only = tangential_forces_absent(reader->parameters());
  if (normal_only) {
    limit = FrictionLimit{};
    limit_basis = "none: the run was imported with the normal force only";
    std::cerr << "gs-analyze: note: " << reader->source() << ": imported with the normal contact force "
              << "only: the tangential parts and a_t read 0, the mobilisation is not measured\n";
  }
  NetworkAnalysis analysis(rate, limit, o);
  const std::size_t without_contacts = add_frames(*reader, analysis, start.strain, worker_count(threads));
  report_tail(*reader);
  if (analysis.frames() == 0)
    throw InputError(reader->source() + ": no frame with contacts at strain >= " + show(start.strain) + " (" +
                     std::to_string(without_contacts) + " without)");
  if (without_contacts > 0)
    std::cerr << "gs-analyze: note: " << reader->source() << ": left out " << without_contacts
              << " frame(s) without contacts\n";
  if (!limit.known())
    std::cerr << "gs-analyze: note: " << reader->source() << ": friction law " << limit_basis
              << "; the mobilisation is not measured\n";
  const NetworkAnalysis::Summary s = analysis.summary();
  run.say_start();
  const NetworkRun report{reader->source(), start.basis, limit_basis, without_contacts, normal_only};
  if (vm.count("json"))
    std::cout << network_json(report, analysis, s, vm.count("per-frame") > 0).str() << "\n";
  else
    print_network(report, s);
  return exit_ok;
}

}  // namespace gs::analyze
