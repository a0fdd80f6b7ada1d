// gs-analyze motion (docs/motion.md): mean-square displacements about the mean flow, D_yy and
// D²min of a run's frames.
#include <omp.h>

#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "commands.hpp"
#include "error.hpp"
#include "frame_pipeline.hpp"
#include "motion.hpp"
#include "options.hpp"
#include "reports.hpp"
#include "run_input.hpp"
#include "text_file.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

namespace {

/// Every grain's D²min of every window as a table (window's first strain, id, centre at the
/// window's start in the primary cell, D²min, neighbours): for pictures.
std::string grain_values(const UnwrappedFrames& frames, const GrainMotion& motion) {
  std::ostringstream out;
  out << std::setprecision(10) << "# strain id x y d2min neighbours\n";
  const auto& starts = motion.window_starts();
  for (std::size_t w = 0; w < starts.size(); ++w) {
    const std::size_t a = starts[w];
    const auto& residuals = motion.window_residuals()[w];
    const std::vector<Vec2> centres = frames.in_cell(a);
    for (std::size_t k = 0; k < residuals.size(); ++k) {
      const Vec2 r = centres[k];
      out << frames.strain()[a] << " " << frames.ids()[k] << " " << r.x << " " << r.y << " " << residuals[k].d2min
          << " " << residuals[k].neighbours << "\n";
    }
  }
  return out.str();
}

}  // namespace

int motion(int argc, char** argv) {
  po::options_description options("options");
  std::string input, flow = "imposed", grains_out;
  double from_strain = -INFINITY;
  long threads = 0;
  GrainMotion::Options o;
  options.add_options()("input", po::value(&input)->required(), "run ('-' = stdin)")(
      "from-strain", po::value(&from_strain),
      "use only frames at this strain or later (default: from the steady state rheology detects)")(
      "affine", po::value(&flow), "mean flow removed: imposed (the cell's, exact), measured (best line "
                                  "of the x displacements against y), none (raw, as LAMMPS compute msd)")(
      "max-lag", po::value(&o.max_lag), "longest MSD lag, strain (default 5)")(
      "fit-from", po::value(&o.fit_from), "D_yy: diffusive range of MSD_y from this lag (default 1)")(
      "fit-to", po::value(&o.fit_to), "... to this lag (default 5)")(
      "origin-every", po::value(&o.origin_every), "strain between MSD time origins (default 0: every frame)")(
      "window", po::value(&o.window), "D2min strain window, a multiple of the frame interval (default 0.1)")(
      "cutoff", po::value(&o.cutoff), "D2min neighbours: centres closer than this, d (default 2.5)")(
      "reach", po::value(&o.reach), "D2min spatial correlation up to this distance, d (default 10)")(
      "bin", po::value(&o.bin), "its bin width, d (default 0.25)")(
      "threads", po::value(&threads)->default_value(0), "time origins and windows at once (0: every core)")(
      "grain-values", po::value(&grains_out), "write every grain's D2min of every window to this file")(
      "json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv,
             "gs-analyze motion RUN [--json]\n\nHow grains move, from the unwrapped centres (image counts; "
             "reconstructed, and said so, for frames without them): mean-square displacement about the mean "
             "flow across (y) and along (x) it against strain lag, the self-diffusion coefficient D_yy / "
             "(shear rate d^2) with its block error, and Falk-Langer's D2min over strain windows with its "
             "distribution and spatial correlation (docs/motion.md).",
             options, positional, vm))
    return exit_ok;
  o.flow = parse_affine_flow(flow);
  omp_set_num_threads(static_cast<int>(worker_count(threads)));
  GrainMotion motion(o);  // options checked before the run is read
  if (!grains_out.empty()) refuse_overwriting(input, grains_out);
  FrameInput run(input, vm.count("from-strain") > 0, from_strain);
  TrajectoryReader* reader = run.reader();
  UnwrappedFrames frames;
  try {
    FrameProgress progress(*reader);
    while (auto record = reader->next()) {
      progress.tick(*record);
      if (const auto* f = std::get_if<Frame>(&*record); f && f->strain >= run.start().strain) frames.add(*f);
    }
    report_tail(*reader);
    motion.compute(frames);
  } catch (const InputError& e) {
    throw InputError(reader->source() + ": " + e.what());
  }
  run.say_start();
  const auto& s = motion.summary();
  if (s.reconstructed)
    std::cerr << "gs-analyze: note: " << reader->source() << ": frames without image counts: reconstructed "
              << "from one frame to the next (largest step about the mean flow " << brief(s.largest_step)
              << " d, below the quarter cell that it needs)\n";
  if (s.frames < frames.frames())
    std::cerr << "gs-analyze: note: " << reader->source() << ": left out the last " << frames.frames() - s.frames
              << " frame(s), off the even strain spacing\n";
  if (!std::isfinite(s.diffusion_error))
    std::cerr << "gs-analyze: warning: " << reader->source() << ": D_yy from " << s.origins
              << " time origin(s) and one segment of " << brief(2 * s.fit_to)
              << " strain: no error bar (a run longer than " << brief(2 * s.fit_to) << " beyond the fit range gives one)\n";
  if (std::abs(s.diffusion_linearity - 1) > 0.2)
    std::cerr << "gs-analyze: warning: " << reader->source() << ": MSD_y is not straight over the fit range "
              << brief(s.fit_from) << " .. " << brief(s.fit_to) << " (the slope of its second half is "
              << brief(s.diffusion_linearity) << " times its first's): D_yy is not yet diffusive there; "
              << "a later --fit-from and --fit-to (and a longer run) move into the diffusive range\n";
  if (!grains_out.empty()) write_text_file(grains_out, grain_values(frames, motion));
  if (vm.count("json")) {
    std::cout << motion_json(reader->source(), s, run.start().basis).str() << "\n";
    return exit_ok;
  }
  std::cout << "# " << reader->source() << ": " << s.frames << " frames of " << s.grains << " grains from strain "
            << brief(s.from_strain) << " (" << run.start().basis << "), every " << brief(s.frame_interval)
            << ", affine flow " << s.flow << (s.reconstructed ? ", image counts reconstructed" : "") << "\n"
            << "# D_yy/(shear_rate d^2) = " << s.diffusion << " +- " << s.diffusion_error << "  (lags "
            << brief(s.fit_from) << " .. " << brief(s.fit_to) << ", " << s.origins << " origins)\n"
            << "# D2min over windows of " << brief(s.window) << " (cutoff " << brief(s.cutoff) << " d, " << s.windows
            << " windows): mean " << s.d2min_mean << ", median " << s.d2min_median << ", 90th percentile "
            << s.d2min_p90 << " d^2; correlation length "
            << (s.correlation_fit.holds ? brief(s.correlation_fit.scale) : "none (" + s.correlation_fit.verdict + ")")
            << "\n# strain_lag msd_y msd_x\n"
            << std::setprecision(6);
  for (std::size_t k = 1; k < s.lags.size(); ++k) std::cout << s.lags[k] << " " << s.msd_y[k] << " " << s.msd_x[k] << "\n";
  return exit_ok;
}

}  // namespace gs::analyze
