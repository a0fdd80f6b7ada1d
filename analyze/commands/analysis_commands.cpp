// gs-analyze rheology, laws, tessellate, correlate and persistence (docs/structure.md, docs/notation.md).
#include <algorithm>
#include <cmath>
#include <optional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "archive.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "correlation.hpp"
#include "error.hpp"
#include "frame_pipeline.hpp"
#include "json.hpp"
#include "reports.hpp"
#include "laws.hpp"
#include "options.hpp"
#include "persistence.hpp"
#include "rheology.hpp"
#include "rheology_report.hpp"
#include "run_input.hpp"
#include "statistics.hpp"
#include "stream.hpp"
#include "tessellation.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

namespace {

void require_positive(const std::string& flag, double value) {
  if (!(value > 0 && std::isfinite(value))) throw UsageError(flag + " must be > 0 and finite; got " + show(value));
}

void print_fit(std::ostream& out, const std::string& name, const ExponentialFit& f) {
  out << std::setprecision(5);
  if (f.holds)
    out << name << " = " << f.scale << " ± " << f.scale_error << ", amplitude " << f.amplitude
        << "  (range " << f.x_min << " .. "
        << f.x_max << ", " << f.points << " points, RMS residual of ln " << f.residual << ")\n";
  else
    out << name << ": " << f.verdict << "\n";
}


}  // namespace

int rheology(int argc, char** argv) {
  po::options_description options("options");
  std::string input;
  options.add_options()("input", po::value(&input)->required(), "archive or stream")(
      "no-profile", "skip the flow profile (the run's state is then 'unknown')")("json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze rheology RUN [--json]\n\nSteady-state averages with "
                         "block-average error bars of nu, sigma_yy, S = -sigma_xy, mu* = S/P, z "
                         "and the measured I; the flow state over the steady frames (homogeneous, "
                         "localised or fractured: gs-analyze profile).", options, positional, vm))
    return exit_ok;
  const Rheology r = measure_rheology(input, !vm.count("no-profile"));
  if (vm.count("json")) {
    std::cout << rheology_json(r) << "\n";
    return exit_ok;
  }
  std::cout << std::setprecision(6) << "source            " << r.source << "\n"
            << "I (imposed)       " << r.inertial_number << "\n"
            << "I (measured)      " << r.measured_inertial_number << "\n"
            << "eta               " << r.cohesion_number << "\n"
            << "steady from       strain " << r.steady_strain << " (" << r.steady_samples << " of "
            << r.samples << " samples)\n";
  auto row = [](const char* name, const Estimate& e) {
    std::cout << std::left << std::setw(18) << name << e.mean << " ± " << e.error << "\n";
  };
  row("nu", r.solid_fraction);
  row("sigma_yy", r.pressure);
  row("S = -sigma_xy", r.shear_stress);
  row("mu*", r.friction);
  row("z", r.coordination);
  std::cout << "verdict           " << r.verdict << "\n"
            << "flow              " << (r.flow_verdict.empty() ? r.flow_state : r.flow_verdict) << "\n";
  return exit_ok;
}

int laws(int argc, char** argv) {
  po::options_description options("options");
  std::vector<std::string> inputs;
  double max_chi2 = 4.0;
  options.add_options()("input", po::value(&inputs)->multitoken()->required(), "runs (archives or streams), or their rheology reports (*.json)")(
      "json", "print JSON")("max-chi2", po::value(&max_chi2), "largest reduced chi^2 for a law to hold");
  po::positional_options_description positional;
  positional.add("input", -1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze laws RUN... [--json]\n\nFits nu = nu_max - a I and "
                         "mu* = mu*_min + b I for each eta across runs (weighted by the error bars), over the "
                         "runs that are steady and homogeneous; the others are listed with their state.",
             options, positional, vm))
    return exit_ok;
  if (!(max_chi2 > 0) || !std::isfinite(max_chi2))
    throw UsageError("--max-chi2 must be > 0 and finite; got " + show(max_chi2));
  std::vector<Rheology> runs;
  for (const auto& in : inputs) {
    const bool report = in.size() > 5 && in.compare(in.size() - 5, 5, ".json") == 0;
    runs.push_back(report ? rheology_from_report(in) : measure_rheology(in));
    if (!std::isfinite(runs.back().cohesion_number) || !std::isfinite(runs.back().inertial_number))
      throw InputError(in + ": no imposed I or eta: the run cannot be grouped for the laws");
  }
  const std::vector<LawFit> fits = fit_laws(runs, max_chi2);
  if (vm.count("json")) {
    std::vector<Json> groups;
    for (const LawFit& f : fits)
      groups.push_back(Json()
                           .number("cohesion_number", f.cohesion_number)
                           .integer("runs", static_cast<long long>(f.runs))
                           .integer("fitted_runs", static_cast<long long>(f.points))
                           .number("nu_max", f.dilatancy.intercept).number("nu_max_error", f.dilatancy.intercept_error)
                           .number("a", -f.dilatancy.slope).number("a_error", f.dilatancy.slope_error)
                           .number("dilatancy_reduced_chi2", f.dilatancy.reduced_chi2)
                           .text("dilatancy_verdict", f.dilatancy_verdict)
                           .number("mu_min", f.friction.intercept).number("mu_min_error", f.friction.intercept_error)
                           .number("b", f.friction.slope).number("b_error", f.friction.slope_error)
                           .number("friction_reduced_chi2", f.friction.reduced_chi2)
                           .text("friction_verdict", f.friction_verdict)
                           .text("excluded", f.excluded));
    std::cout << json_array(groups) << "\n";
    return exit_ok;
  }
  std::cout << std::setprecision(5);
  for (const LawFit& f : fits) {
    const LineFit &dil = f.dilatancy, &fri = f.friction;
    std::cout << "eta " << f.cohesion_number << ": " << f.points << " steady homogeneous runs\n"
              << "  nu  = " << dil.intercept << " ± " << dil.intercept_error << " - (" << -dil.slope << " ± "
              << dil.slope_error << ") I   chi2/dof " << dil.reduced_chi2 << "  " << f.dilatancy_verdict << "\n"
              << "  mu* = " << fri.intercept << " ± " << fri.intercept_error << " + (" << fri.slope << " ± "
              << fri.slope_error << ") I   chi2/dof " << fri.reduced_chi2 << "  " << f.friction_verdict << "\n";
    if (!f.excluded.empty()) std::cout << "  excluded:" << f.excluded << "\n";
  }
  return exit_ok;
}

int tessellate(int argc, char** argv) {
  po::options_description options("options");
  std::string input, output;
  double margin = 0.0;
  long threads = 0;
  options.add_options()("input", po::value(&input)->required(), "archive or stream ('-' = stdin)")(
      "output,o", po::value(&output), "write the frames with nu_i (stream, '-' = stdout, or *.h5)")(
      "margin", po::value(&margin), "image margin around the cell, in d (0: automatic, widened until verified)")(
      "threads", po::value(&threads)->default_value(0), "frames tessellated at once (0: every core)")("json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze tessellate RUN [-o OUT] [--margin M]\n\nRadical (power) "
                         "tessellation of every frame (CGAL); per-grain cell area and local solid "
                         "fraction nu_i; hidden grains counted; sum of areas checked against L H.",
             options, positional, vm))
    return exit_ok;
  Run run(input);
  TrajectoryReader* reader = &run.reader();
  std::unique_ptr<TrajectoryWriter> writer;
  if (!output.empty()) {
    refuse_overwriting(input, output);
    writer = open_writer(output, format_for(output), reader->parameters());
  }
  const unsigned workers = worker_count(threads);
  TessellationPool pool(margin, workers);
  TessellationStatistics statistics(margin);
  FrameProgress progress(*reader);
  map_frames<TessellatedFrame>(
      *reader, workers,
      [&](Frame& frame, unsigned worker) { return tessellated_frame(pool.compute(frame, worker)); },
      [&](Record& record, std::optional<TessellatedFrame>& cells) {
        progress.tick(record);
        if (cells) {
          statistics.add(*cells);
          std::get<Frame>(record).local_solid_fraction = std::move(cells->solid_fractions);
        }
        if (writer) writer->write(record);
      });
  if (writer) {
    if (!reader->problem().empty()) writer->note_incomplete(reader->source() + ": " + reader->problem());
    writer->close();
  }
  report_tail(*reader);
  if (statistics.frames() == 0) throw InputError(reader->source() + ": no frame to tessellate");
  const TessellationSummary t = statistics.summary();
  if (output == "-") return exit_ok;  // stdout carries the frames
  if (vm.count("json")) {
    std::cout << tessellate_json(t).str() << "\n";
  } else {
    std::cout << std::setprecision(6) << "frames                " << t.frames << "\n"
              << "hidden grains         " << t.hidden_grains << "\n"
              << "max |sum A - LH|/LH   " << t.max_area_error << "\n"
              << "mean nu_i             " << t.mean_local_solid_fraction << "\n"
              << "nu_i range            " << t.min_local_solid_fraction << " .. " << t.max_local_solid_fraction << "\n";
  }
  return exit_ok;
}

int correlate(int argc, char** argv) {
  po::options_description options("options");
  std::string input, method = "fft";
  double spacing = 0.25, max_radius = 10.0, fit_min = -1.0, margin = 0.0, from_strain = -INFINITY;
  long threads = 0;
  options.add_options()("input", po::value(&input)->required(), "archive or stream ('-' = stdin)")(
      "spacing", po::value(&spacing), "grid spacing in d (default d/4; grains: distance bin, default d/10)")(
      "max-radius", po::value(&max_radius), "largest R of F(R), in d")(
      "fit-min", po::value(&fit_min),
      "smallest R of the exponential fit (default: one grid spacing; grains: 1 d, past the contact peak)")(
      "method", po::value(&method),
      "fft (default), direct (real-space sum on the same grid) or grains (grain pairs, no grid)")(
      "margin", po::value(&margin), "tessellation image margin, in d (0: automatic)")(
      "from-strain", po::value(&from_strain),
      "use only frames at this strain or later (default: from the steady state rheology detects)")(
      "threads", po::value(&threads)->default_value(0), "frames analysed at once (0: every core)")(
      "json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze correlate RUN [--spacing S] [--method fft|direct|grains]\n\n"
                         "Autocorrelation F(R) of the local solid fraction field, frame-averaged "
                         "and radially averaged, and the correlation length L_c of a fit A exp(-R/L_c) (amplitude A free: F is not a pure exponential below a grain).",
             options, positional, vm))
    return exit_ok;
  const auto chosen = LocalSolidFractionCorrelation::parse_method(method);
  require_positive("--spacing", spacing);
  require_positive("--max-radius", max_radius);
  if (vm.count("fit-min") && !(fit_min >= 0 && std::isfinite(fit_min)))
    throw UsageError("--fit-min must be >= 0 and finite; got " + show(fit_min));
  FrameInput run(input, vm.count("from-strain") > 0, from_strain);
  const AnalysisStart start = run.start();
  if (!vm.count("spacing")) spacing = LocalSolidFractionCorrelation::default_spacing(chosen);
  TrajectoryReader* reader = run.reader();
  LocalSolidFractionCorrelation correlation(chosen, spacing, max_radius);
  const unsigned workers = worker_count(threads);
  TessellationPool pool(margin, workers);
  FrameProgress progress(*reader);
  using Terms = LocalSolidFractionCorrelation::Terms;
  map_frames<Terms>(
      *reader, workers,
      [&](Frame& frame, unsigned worker) {
        return correlation.terms(frame, [&]() -> const RadicalTessellation& { return pool.compute(frame, worker); });
      },
      [&](Record& record, std::optional<Terms>& t) {
        progress.tick(record);
        if (t) correlation.add(*t, std::get<Frame>(record).strain);
      },
      [&](const Frame& frame) { return frame.strain >= start.strain; });
  report_tail(*reader);
  if (correlation.frames() == 0) throw InputError(reader->source() + ": no frame to correlate");
  const auto s = correlation.summary(vm.count("fit-min") ? fit_min : -1.0);
  run.say_start();
  if (vm.count("json")) {
    std::cout << correlate_json(s, start.basis, method).str() << "\n";
    return exit_ok;
  }
  std::cout << "# frames " << s.frames << " (strain " << brief(s.from_strain) << " to " << brief(s.to_strain)
            << ", from " << start.basis << "), method " << method << ", spacing "
            << spacing << ", anisotropy " << s.anisotropy << "\n# ";
  print_fit(std::cout, "L_c", s.fit);
  std::cout << "# R F(R)\n" << std::setprecision(6);
  for (std::size_t k = 0; k < s.radii.size(); ++k) std::cout << s.radii[k] << " " << s.values[k] << "\n";
  return exit_ok;
}

int persistence(int argc, char** argv) {
  po::options_description options("options");
  std::vector<std::string> inputs;
  long max_lag = 0;
  double floor = 0.05, from_strain = -INFINITY;
  options.add_options()("input", po::value(&inputs)->multitoken()->required(), "runs ('-' = stdin)")(
      "max-lag", po::value(&max_lag), "largest lag in frames (default: half the frames)")(
      "floor", po::value(&floor), "fit P(D) down to this value")(
      "from-strain", po::value(&from_strain),
      "use only frames at this strain or later (default: each run from the steady state rheology detects)")(
      "json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", -1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze persistence RUN... [--json]\n\nContact persistence P(D), "
                         "D = shear rate x T, averaged over time origins; D_p from an exponential "
                         "fit; with several runs, a check that their curves collapse.",
             options, positional, vm))
    return exit_ok;
  if (max_lag < 0) throw UsageError("--max-lag must be >= 0 (0: half the frames); got " + std::to_string(max_lag));
  if (!(floor > 0 && floor < 1)) throw UsageError("--floor must be in (0, 1); got " + show(floor));
  std::vector<ContactPersistence> curves;
  std::vector<ContactPersistence::Summary> summaries;
  std::vector<std::string> names;
  std::vector<AnalysisStart> starts;
  for (const auto& in : inputs) {
    FrameInput run(in, vm.count("from-strain") > 0, from_strain);
    starts.push_back(run.start());
    TrajectoryReader* reader = run.reader();
    ContactPersistence p(static_cast<std::size_t>(max_lag));
    while (auto record = reader->next())
      if (const auto* f = std::get_if<Frame>(&*record); f && f->strain >= starts.back().strain) p.add(*f);
    report_tail(*reader);
    try {
      p.compute();
    } catch (const InputError& e) {
      throw InputError(reader->source() + ": " + e.what());
    }
    const auto s = p.summary(floor);
    run.say_start();
    if (s.dropped_frames)
      std::cerr << "gs-analyze: note: " << reader->source() << ": left out the last "
                << s.dropped_frames << " frame(s), off the even time spacing\n";
    if (s.too_coarse)
      std::cerr << "gs-analyze: warning: " << reader->source() << ": frames every " << brief(s.frame_interval)
                << " of strain, coarser than the " << ContactPersistence::needed_interval
                << " that P(D) needs: D_p comes out biased upwards (+13-18 % at 0.5; docs/accuracy.md); "
                   "write frames every 0.1 (gs-sim --frame-every 0.1)\n";
    summaries.push_back(s);
    curves.push_back(std::move(p));
    names.push_back(reader->source());
  }
  // Collapse: every curve against the first.
  double collapse = 0.0;
  for (std::size_t c = 1; c < curves.size(); ++c) collapse = std::max(collapse, collapse_difference(curves[0], curves[c]));
  if (vm.count("json")) {
    std::vector<Json> runs;
    for (std::size_t c = 0; c < curves.size(); ++c)
      runs.push_back(persistence_json(names[c], summaries[c], starts[c].basis));
    Json report;
    report.objects("runs", runs);
    if (curves.size() > 1) report.number("collapse_max_difference", collapse).boolean("collapse", collapse < 0.05);
    std::cout << report.str() << "\n";
    return exit_ok;
  }
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& s = summaries[c];
    std::cout << "# " << names[c] << ": " << s.frames << " frames from strain " << brief(s.from_strain) << " ("
              << starts[c].basis << "); ";
    print_fit(std::cout, "D_p", s.fit);
    std::cout << "# T D=shear_rate*T P\n" << std::setprecision(6);
    for (std::size_t k = 0; k < s.values.size(); ++k)
      std::cout << s.time_lags[k] << " " << s.strain_lags[k] << " " << s.values[k] << "\n";
  }
  if (curves.size() > 1)
    std::cout << "# collapse: max |P_a(D) - P_b(D)| = " << collapse
              << (collapse < 0.05 ? " (curves collapse)" : " (curves do not collapse)") << "\n";
  return exit_ok;
}

}  // namespace gs::analyze
