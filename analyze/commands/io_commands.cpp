// gs-analyze info, pack, cat and export: inspecting, converting and exporting trajectories.
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "archive.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "error.hpp"
#include "json.hpp"
#include "lammps_dump.hpp"
#include "lammps_import.hpp"
#include "options.hpp"
#include "stream.hpp"
#include "trajectory.hpp"
#include "whole_output.hpp"
#include "xyz.hpp"

namespace gs::analyze {

int info(int argc, char** argv) {
  po::options_description options("options");
  std::string input;
  options.add_options()("input", po::value(&input)->required(), "archive or stream ('-' = stdin)")(
      "json", "print JSON instead of a table")(
      "config", "print the run's parameters as an INI file that gs-sim --config replays");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze info RUN [--json | --config]\n\nSummarises a trajectory: frames, grains, "
                         "time and strain range, parameters, contacts per frame.",
             options, positional, vm))
    return exit_ok;
  auto reader = open_reader(input);
  if (vm.count("config")) {
    if (vm.count("json")) throw UsageError("--config and --json exclude each other");
    if (reader->parameters().empty()) throw InputError(reader->source() + ": no parameters to replay");
    // The keys as /parameters stores them; gs-sim --config skips those that describe the run
    // (version, command line, start, threads, derived times).
    std::cout << "# parameters of " << reader->source() << " (gs-sim --config FILE -o OUTPUT)\n";
    for (const auto& [key, value] : reader->parameters()) std::cout << key << " = " << value << "\n";
    return exit_ok;
  }
  long frames = 0, samples = 0;
  std::size_t grains = 0, min_contacts = 0, max_contacts = 0, total_contacts = 0;
  double t0 = NAN, t1 = NAN, g0 = NAN, g1 = NAN, h0 = NAN, h1 = NAN, length = NAN;
  bool images = false;
  while (auto record = reader->next()) {
    if (const auto* frame = std::get_if<Frame>(&*record)) {
      const std::size_t c = frame->contacts.size();
      if (frames == 0) {
        grains = frame->size();
        t0 = frame->time;
        g0 = frame->strain;
        h0 = frame->box.height();
        length = frame->box.length();
        min_contacts = max_contacts = c;
        images = !frame->image.empty();
      }
      t1 = frame->time;
      g1 = frame->strain;
      h1 = frame->box.height();
      min_contacts = std::min(min_contacts, c);
      max_contacts = std::max(max_contacts, c);
      total_contacts += c;
      ++frames;
    } else {
      ++samples;
    }
  }
  report_tail(*reader);
  const double mean_contacts = frames > 0 ? double(total_contacts) / double(frames) : 0.0;
  std::ostringstream out;
  out << std::setprecision(10);
  if (vm.count("json")) {
    Json parameters;
    for (const auto& [key, value] : reader->parameters()) parameters.text(key, value);
    out << Json()
               .text("source", reader->source())
               .integer("frames", frames)
               .integer("observable_samples", samples)
               .integer("grains", static_cast<long long>(grains))
               .number("length", frames ? length : 0)
               .array("height", {frames ? h0 : 0, frames ? h1 : 0})
               .array("time", {frames ? t0 : 0, frames ? t1 : 0})
               .array("strain", {frames ? g0 : 0, frames ? g1 : 0})
               .object("contacts_per_frame", Json()
                                                 .integer("min", static_cast<long long>(min_contacts))
                                                 .number("mean", mean_contacts)
                                                 .integer("max", static_cast<long long>(max_contacts)))
               .boolean("image_counts", images)
               .boolean("complete", reader->problem().empty())
               .object("parameters", parameters)
               .str()
        << "\n";
  } else {
    out << "source              " << reader->source() << "\n";
    out << "frames              " << frames << "\n";
    out << "observable samples  " << samples << "\n";
    out << "grains              " << grains << "\n";
    if (frames > 0) {
      out << "cell length L       " << length << "\n";
      out << "cell height H       " << h0 << " .. " << h1 << "\n";
      out << "time                " << t0 << " .. " << t1 << "\n";
      out << "strain              " << g0 << " .. " << g1 << "\n";
      out << "contacts per frame  min " << min_contacts << ", mean " << mean_contacts << ", max "
          << max_contacts << "\n";
      out << "image counts        " << (images ? "yes" : "no (positions wrapped; motion needs them)") << "\n";
    }
    out << "complete            " << (reader->problem().empty() ? "yes" : "no: " + reader->problem())
        << "\n";
    out << "parameters          " << reader->parameters().size() << "\n";
    for (const auto& [key, value] : reader->parameters())
      out << "  " << std::left << std::setw(22) << key << " " << value << "\n";
  }
  std::cout << out.str();
  return exit_ok;
}

namespace {

/// Copies every stride-th frame of records [first, last) (and the observables between them) to
/// a writer, and the source's incompleteness with them (a copy of a damaged run says so).
void copy_records(TrajectoryReader& reader, TrajectoryWriter& writer, long first, long last,
                  long stride = 1) {
  long index = 0;
  while (auto record = reader.next()) {
    if (const auto* frame = std::get_if<Frame>(&*record)) {
      if (index >= first && index < last && (index - first) % stride == 0) writer.write(*frame);
      ++index;
    } else if ((index > first && index <= last) || (first == 0 && index == 0)) {
      // Samples taken after a kept frame (or before the first frame of the run) are kept.
      writer.write(std::get<Observables>(*record));
    }
  }
  if (!reader.problem().empty()) writer.note_incomplete(reader.source() + ": " + reader.problem());
}

/// The frames [first, last) every `stride` that --frames selects from `input`. A file's frames
/// are counted first (negative indices count from the end, and a range past the end is seen);
/// stdin can be read only once, so there a negative index is refused. A range that selects
/// no frame is an error, before any output is written.
void select_frames(const std::string& input, const std::string& range, long& first, long& last,
                   long& stride) {
  first = 0;
  last = std::numeric_limits<long>::max();
  stride = 1;
  if (range.empty()) return;
  long count = std::numeric_limits<long>::max();
  if (readable_once(input)) {
    if (range.find('-') != std::string::npos)
      throw UsageError("negative frame indices need a file, not " + std::string(input == "-" ? "stdin" : "a pipe"));
  } else {
    auto counter = open_reader(input);
    count = 0;
    while (auto record = counter->next())
      if (std::holds_alternative<Frame>(*record)) ++count;
  }
  parse_range(range, count, first, last, stride);
  if (first >= last)
    throw UsageError("--frames " + range + " selects no frame" +
                     (readable_once(input) ? std::string() : " of the " + std::to_string(count) + " in " + input));
}

}  // namespace

int pack(int argc, char** argv) {
  po::options_description options("options");
  std::string input, output;
  options.add_options()("input", po::value(&input)->required(), "stream ('-' = stdin)")(
      "output,o", po::value(&output)->required(), "archive to write (*.h5)")(
      "compress", "shuffle + deflate every series: a quarter smaller, written 15 and read 3.6 times slower");
  po::positional_options_description positional;
  positional.add("input", 1).add("output", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze pack STREAM -o RUN.h5\n\nPacks a stream into an HDF5/H5MD "
                         "archive (written to a temporary name, then renamed).",
             options, positional, vm))
    return exit_ok;
  refuse_overwriting(input, output);
  auto reader = open_reader(input);
  ArchiveLayout layout;
  layout.compress = vm.count("compress") > 0;
  ArchiveWriter writer(output, reader->parameters(), layout);
  copy_records(*reader, writer, 0, std::numeric_limits<long>::max());
  writer.close();
  report_tail(*reader);
  return exit_ok;
}

int cat(int argc, char** argv) {
  po::options_description options("options");
  std::string input, output = "-", range;
  options.add_options()("input", po::value(&input)->required(), "archive or stream ('-' = stdin)")(
      "output,o", po::value(&output), "stream to write (default '-' = stdout)")(
      "frames", po::value(&range),
      "frame range A:B or A:B:S (half-open; negative counts from the end; every S-th frame)");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze cat RUN [--frames A:B[:S]] [-o OUT]\n\nWrites frames of "
                         "an archive or stream as a stream, with the observables sampled among "
                         "them.",
             options, positional, vm))
    return exit_ok;
  long first = 0, last = 0, stride = 1;
  select_frames(input, range, first, last, stride);
  auto reader = open_reader(input);
  refuse_overwriting(input, output);
  StreamWriter writer(output, reader->parameters(), StreamWriter::Mode::whole);
  copy_records(*reader, writer, first, last, stride);
  writer.close();
  report_tail(*reader);
  return exit_ok;
}

int export_frames(int argc, char** argv) {
  po::options_description options("options");
  std::string input, output = "-", contacts, format = "lammps", range;
  options.add_options()("input", po::value(&input)->required(), "archive or stream ('-' = stdin)")(
      "output,o", po::value(&output), "file to write (default '-' = stdout)")(
      "format", po::value(&format), "lammps (dump custom) or xyz (extended XYZ, ASE's names)")(
      "contacts", po::value(&contacts), "also write contacts as a LAMMPS dump local to this file")(
      "frames", po::value(&range), "frame range A:B (half-open; negative counts from the end)")(
      "no-time", "LAMMPS dump without ITEM: TIME, for readers that want the 9-line header (MDAnalysis 2.4)");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze export RUN [--format lammps|xyz] [-o OUT] [--contacts FILE]\n\n"
                         "Exports frames for LAMMPS (read_dump), OVITO, MDAnalysis and ASE: grain ids\n"
                         "from 1 in the LAMMPS dump, ITEM: TIME, radius, mass and the local solid\n"
                         "fraction of a tessellated run (docs/trajectory-format.md, \"Exports\").",
             options, positional, vm))
    return exit_ok;
  if (format != "lammps" && format != "xyz")
    throw UsageError("--format must be lammps or xyz; got '" + format + "'");
  if (!contacts.empty() && format != "lammps")
    throw UsageError("--contacts needs --format lammps");
  if (vm.count("no-time") && format != "lammps") throw UsageError("--no-time needs --format lammps");
  long first = 0, last = 0, stride = 1;
  select_frames(input, range, first, last, stride);
  if (stride != 1) throw UsageError("--frames of export takes A:B, no stride; got " + range);
  refuse_same_files({{"input", input}}, {{"--output", output}, {"--contacts", contacts}});
  auto reader = open_reader(input);
  // Each file appears under its name only complete (WholeOutput): a failure keeps what was there.
  std::unique_ptr<WholeOutput> whole_file, whole_contacts;
  std::ofstream file, contact_file;
  if (output != "-") {
    whole_file = std::make_unique<WholeOutput>(output);
    file.open(whole_file->write_path());
    if (!file) throw InputError("cannot open " + output + " for writing: " + std::strerror(errno));
  }
  if (!contacts.empty()) {
    whole_contacts = std::make_unique<WholeOutput>(contacts);
    contact_file.open(whole_contacts->write_path());
    if (!contact_file) throw InputError("cannot open " + contacts + " for writing: " + std::strerror(errno));
  }
  std::ostream& out = output == "-" ? std::cout : file;
  out << std::setprecision(17);
  contact_file << std::setprecision(17);
  long index = 0;
  while (auto record = reader->next()) {
    const auto* frame = std::get_if<Frame>(&*record);
    if (!frame) continue;
    if (index < first || index >= last) {
      ++index;
      continue;
    }
    ++index;
    if (format == "xyz") {
      write_xyz(out, *frame);
      continue;
    }
    const bool time = !vm.count("no-time");
    write_lammps(out, *frame, time);
    if (!contacts.empty()) write_lammps_contacts(contact_file, *frame, time);
  }
  out.flush();
  if (!out) throw InputError("cannot write " + output + ": " + std::strerror(errno));
  if (output != "-") {
    file.close();
    if (!file) throw InputError("cannot write " + output + ": " + std::strerror(errno));
  }
  if (!contacts.empty()) {
    contact_file.close();
    if (!contact_file) throw InputError("cannot write " + contacts + ": " + std::strerror(errno));
  }
  if (whole_file) whole_file->commit();
  if (whole_contacts) whole_contacts->commit();
  report_tail(*reader);
  return exit_ok;
}

int import_run(int argc, char** argv) {
  po::options_description options("options");
  LammpsImport o;
  options.add_options()("input", po::value(&o.input)->required(), "LAMMPS text dump (dump atom or custom)")(
      "output,o", po::value(&o.output)->required(), "trajectory to write (*.h5: archive; else a stream)")(
      "contacts", po::value(&o.contacts), "LAMMPS dump local of the contacts, at the same steps")(
      "pressure", po::value(&o.pressure)->required(), "imposed pressure sigma_yy, in the dump's units (force/length)")(
      "shear-rate", po::value(&o.shear_rate)->required(), "imposed shear rate, in the dump's units (1/time)")(
      "cohesion-number", po::value(&o.cohesion_number), "the run's cohesion number eta (default 0)")(
      "density", po::value(&o.density), "mass per area when the dump has no mass column (m = density pi r^2)")(
      "timestep", po::value(&o.timestep), "time per step, when the dump has no ITEM: TIME")(
      "diameter", po::value(&o.diameter), "unit of length (default: the first snapshot's mean diameter)")(
      "mass", po::value(&o.mass), "unit of mass (default: the first snapshot's mean mass)")(
      "contact-columns", po::value(&o.contact_columns),
      "the contact dump's columns by role, e.g. id1=c_p[1],id2=c_p[2],fx=c_f[1]+c_t[1],fy=c_f[2]+c_t[2] "
      "(roles: id1 id2, fn ft or fx fy = force on id1 from id2, overlap)");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv,
             "gs-analyze import DUMP [--contacts LOCAL] --pressure P --shear-rate RATE -o RUN\n\n"
             "Imports a LAMMPS run (a 2D dump with id, x y or xs ys, vx vy, radius or diameter, and\n"
             "optionally mass, omegaz; its dump local of contacts) into a trajectory in reduced units\n"
             "(d = m = P = 1), with the observables recomputed from the contacts, so that every\n"
             "analysis runs on it (docs/trajectory-format.md, \"Importing a LAMMPS run\").",
             options, positional, vm))
    return exit_ok;
  std::string command;
  for (int k = 0; k < argc; ++k) command += (k ? " " : "gs-analyze ") + std::string(argv[k]);
  const ImportSummary s = import_lammps(o, command);
  const ImportUnits& u = s.units;
  // With the stream on stdout (-o -), the report goes to stderr: stdout carries data only.
  std::ostream& report = o.output == "-" ? std::cerr : std::cout;
  report << "imported " << s.snapshots << " snapshots of " << s.grains << " grains from " << o.input
            << (o.contacts.empty() ? std::string(" (no contacts: frames only; rheology needs --contacts)")
                                   : " and " + o.contacts)
            << " into " << o.output << "\nunits: d = " << show(u.length) << ", m = " << show(u.mass)
            << ", sqrt(m/P) = " << show(u.time) << "; I = " << show(s.inertial_number) << "\n";
  if (s.normal_only)
    std::cerr << "gs-analyze: note: " << o.contacts << ": the normal force only (no tangential force): "
              << "the network and the normal part of the stress are real; the analyses that need the "
                 "tangential part (rheology's mu*, the network's tangential parts) refuse or say so\n";
  if (std::abs(s.measured_inertial_number / s.inertial_number - 1.0) > 0.01)
    std::cerr << "gs-analyze: warning: " << o.input << ": the tilt gives a mean shear rate of "
              << brief(s.measured_inertial_number / u.time) << ", not the " << show(o.shear_rate)
              << " of --shear-rate\n";
  return exit_ok;
}

}  // namespace gs::analyze
