// gs-analyze fields (docs/fields.md): coarse-grained maps of a run's frames, written as an HDF5
// file.
#include <omp.h>

#include <iomanip>
#include <iostream>

#include "cli.hpp"
#include "commands.hpp"
#include "error.hpp"
#include "fields.hpp"
#include "frame_pipeline.hpp"
#include "h5.hpp"
#include "options.hpp"
#include "reports.hpp"
#include "run_input.hpp"
#include "trajectory.hpp"
#include "whole_output.hpp"

namespace gs::analyze {

namespace {

/// The maps as /fields/NAME datasets [ny][nx] (stress [ny][nx][2][2], velocity [ny][nx][2]),
/// with the grid and kernel as attributes; the file appears only complete (WholeOutput).
void write_fields(const std::string& path, const CoarseGrainedFields::Maps& m, const std::string& source) {
  WholeOutput output(path);
  {
    h5::Handle file = h5::create_file(output.write_path());
    const hid_t f = file.get();
    const hsize_t ny = m.ny, nx = m.nx;
    h5::write_double_dataset(f, "/fields/solid_fraction", {ny, nx}, m.solid_fraction.data());
    h5::write_double_dataset(f, "/fields/density", {ny, nx}, m.density.data());
    std::vector<double> velocity(2 * nx * ny), kinetic(4 * nx * ny), contact(4 * nx * ny);
    for (std::size_t k = 0; k < nx * ny; ++k) {
      velocity[2 * k] = m.velocity_x[k];
      velocity[2 * k + 1] = m.velocity_y[k];
      for (int q = 0; q < 4; ++q) {
        kinetic[4 * k + q] = m.kinetic_stress[q][k];
        contact[4 * k + q] = m.contact_stress[q][k];
      }
    }
    h5::write_double_dataset(f, "/fields/velocity", {ny, nx, 2}, velocity.data());
    h5::write_double_dataset(f, "/fields/kinetic_stress", {ny, nx, 2, 2}, kinetic.data());
    h5::write_double_dataset(f, "/fields/contact_stress", {ny, nx, 2, 2}, contact.data());
    auto group = h5::open_group(f, "/fields");
    h5::write_string_attribute(group.get(), "source", source);
    h5::write_string_attribute(group.get(), "kernel", m.kernel);
    h5::write_double_scalar_attribute(group.get(), "width", m.width);
    h5::write_double_scalar_attribute(group.get(), "spacing", m.spacing);
    h5::write_double_scalar_attribute(group.get(), "length", m.length);
    h5::write_double_scalar_attribute(group.get(), "mean_height", m.height);
    h5::write_double_scalar_attribute(group.get(), "frames", static_cast<double>(m.frames));
    h5::write_double_scalar_attribute(group.get(), "integral_error", m.integral_error);
    h5::check(H5Fflush(f, H5F_SCOPE_GLOBAL), "cannot write " + path);
  }
  output.commit();
}

}  // namespace

int fields(int argc, char** argv) {
  po::options_description options("options");
  std::string input, output, kernel = "gaussian";
  double from_strain = -INFINITY;
  long threads = 0;
  CoarseGrainedFields::Options o;
  options.add_options()("input", po::value(&input)->required(), "run ('-' = stdin)")(
      "output,o", po::value(&output)->required(), "HDF5 file of the maps")(
      "kernel", po::value(&kernel), "gaussian (width = standard deviation, cut at 3 w) or lucy (width = cut-off)")(
      "width", po::value(&o.width), "kernel width w, d (default 1)")(
      "spacing", po::value(&o.spacing), "grid spacing, d (default 0: w/2)")(
      "from-strain", po::value(&from_strain),
      "use only frames at this strain or later (default: from the steady state rheology detects)")(
      "threads", po::value(&threads)->default_value(0), "a frame's chunks summed at once (0: every core)")(
      "json", "print JSON");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv,
             "gs-analyze fields RUN -o FIELDS.h5 [--json]\n\nCoarse-grained 2D maps (Goldhirsch's kernel method) of "
             "the solid fraction, density, velocity and the kinetic and contact stress over the cell, averaged over "
             "the frames; the maps integrate to the cell's totals (docs/fields.md).",
             options, positional, vm))
    return exit_ok;
  o.kernel = parse_kernel(kernel);
  omp_set_num_threads(static_cast<int>(worker_count(threads)));
  refuse_overwriting(input, output);
  FrameInput run(input, vm.count("from-strain") > 0, from_strain);
  TrajectoryReader* reader = run.reader();
  CoarseGrainedFields fields(run.run().shear_rate(), o);
  if (fields.too_coarse())
    std::cerr << "gs-analyze: warning: --spacing " << brief(o.spacing) << " is coarser than half the kernel width "
              << brief(o.width) << ": the maps alias (the default spacing is w/2)\n";
  try {
    FrameProgress progress(*reader);
    while (auto record = reader->next()) {
      progress.tick(*record);
      if (const auto* f = std::get_if<Frame>(&*record); f && f->strain >= run.start().strain) fields.add(*f);
    }
    report_tail(*reader);
    fields.finish();
  } catch (const InputError& e) {
    throw InputError(reader->source() + ": " + e.what());
  }
  run.say_start();
  write_fields(output, fields.maps(), reader->source());
  const auto& m = fields.maps();
  if (vm.count("json")) {
    std::cout << fields_json(reader->source(), m, run.start().basis, output).str() << "\n";
    return exit_ok;
  }
  std::cout << "# " << reader->source() << ": " << m.frames << " frames (" << run.start().basis << "), " << m.kernel
            << " kernel of width " << brief(m.width) << " d on " << m.nx << " x " << m.ny << " nodes (spacing "
            << brief(m.spacing) << " d) -> " << output << "\n# integrals against the cell's totals: largest relative "
            << "difference " << m.integral_error << "\n";
  return exit_ok;
}

}  // namespace gs::analyze
