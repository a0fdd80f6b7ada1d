// gs-sim: plane shear of cohesive polydisperse disks at imposed pressure and shear rate.
#include <omp.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "archive.hpp"
#include "cli.hpp"
#include "error.hpp"
#include "simulation.hpp"
#include "stream.hpp"
#include "version.hpp"

namespace po = boost::program_options;
using namespace gs;
using gs::sim::SimParameters;
using gs::sim::Simulation;

namespace {

struct Options {
  SimParameters parameters;
  std::string output;
  std::string config;
  std::string init;
  std::string summary;
  int threads = 0;
  bool resume = false;
  bool quiet = false;
};

po::options_description physics_options(SimParameters& p) {
  po::options_description o("run parameters (also accepted in --config files, same keys)");
  o.add_options()
    ("grains,N", po::value(&p.grains)->default_value(p.grains), "number of disks N")
    ("inertial-number,I", po::value(&p.inertial_number)->default_value(p.inertial_number), "I = shear rate sqrt(m/P)")
    ("cohesion-number", po::value(&p.cohesion_number)->default_value(p.cohesion_number), "eta = gamma^2 / (2 k_n P)")
    ("strain", po::value(&p.strain)->default_value(p.strain), "total shear strain")
    ("seed", po::value(&p.seed)->default_value(p.seed), "random seed of the start")
    ("stiffness", po::value(&p.stiffness)->default_value(p.stiffness), "k_n / P")
    ("stiffness-ratio", po::value(&p.stiffness_ratio)->default_value(p.stiffness_ratio), "k_t / k_n")
    ("friction", po::value(&p.friction)->default_value(p.friction), "Coulomb friction coefficient mu")
    ("restitution", po::value(&p.restitution)->default_value(p.restitution), "restitution e of a binary collision")
    ("diameter-min", po::value(&p.diameter_min)->default_value(p.diameter_min), "smallest diameter / d")
    ("diameter-max", po::value(&p.diameter_max)->default_value(p.diameter_max), "largest diameter / d")
    ("time-step", po::value(&p.time_step)->default_value(p.time_step), "dt / t_c (t_c: collision time of the lightest pair)")
    ("pressure-damping", po::value(&p.pressure_damping)->default_value(p.pressure_damping), "g_P of dH/dt = (sigma_yy - P) L / g_P; inf fixes H")
    ("aspect-ratio", po::value(&p.aspect_ratio)->default_value(p.aspect_ratio), "L / H at solid fraction 0.8")
    ("initial-solid-fraction", po::value(&p.initial_solid_fraction)->default_value(p.initial_solid_fraction), "solid fraction of the contact-free start")
    ("skin", po::value(&p.skin)->default_value(p.skin), "Verlet-list skin / d")
    ("frame-every", po::value(&p.frame_every)->default_value(p.frame_every), "strain between configurations written")
    ("observe-every", po::value(&p.observe_every)->default_value(p.observe_every), "strain between observable samples")
    ("checkpoint-every", po::value(&p.checkpoint_every)->default_value(p.checkpoint_every), "strain between checkpoints")
    ("coulomb-limit", po::value(&p.coulomb_limit)->default_value(p.coulomb_limit), "friction limited by the elastic normal force k_n h (elastic) or by the total f_n (total)")
    ("dashpot-pull", po::value(&p.dashpot_pull)->default_value(p.dashpot_pull), "let the dashpot pull as grains separate (false: k_n h + g_n dh/dt clipped at 0)");
  return o;
}

std::string join_command_line(int argc, char** argv) {
  std::string s;
  for (int k = 0; k < argc; ++k) s += (k ? " " : "") + std::string(argv[k]);
  return s;
}

std::optional<Options> parse(int argc, char** argv) {
  Options o;
  po::options_description run("run control");
  run.add_options()
    ("help,h", "show this help and exit")
    ("output,o", po::value(&o.output)->required(), "trajectory: *.h5 archive, other names a stream, '-' a stream on stdout")
    ("config", po::value(&o.config), "read parameters from an INI file (keys as the long options)")
    ("threads", po::value(&o.threads)->default_value(0), "OpenMP threads (0: OMP_NUM_THREADS or all cores)")
    ("init", po::value(&o.init), "start from FILE[:FRAME] of a trajectory (default: its last frame)")
    ("resume", "continue a killed run from the checkpoint beside --output")
    ("summary", po::value(&o.summary), "write a JSON summary of the run to this file")
    ("quiet,q", "no progress bar");
  auto physics = physics_options(o.parameters);
  po::options_description all;
  all.add(run).add(physics);
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, all), vm);
  if (vm.count("help")) {
    std::cout << "usage: gs-sim [options] -o OUTPUT\n\n"
                 "Simulates plane shear of polydisperse cohesive disks in a Lees-Edwards cell at\n"
                 "imposed pressure P and shear rate (units d = m = P = 1), writing configurations,\n"
                 "contact lists and observables.\n\n"
              << run << "\n" << physics << "\n";
    return std::nullopt;
  }
  if (vm.count("config")) {
    std::ifstream file(vm["config"].as<std::string>());
    if (!file) throw InputError("cannot read --config file " + vm["config"].as<std::string>());
    po::store(po::parse_config_file(file, physics), vm);
  }
  po::notify(vm);
  o.resume = vm.count("resume") > 0;
  o.quiet = vm.count("quiet") > 0;
  if (!o.resume) o.parameters.validate();
  if (o.threads < 0) throw UsageError("--threads must be >= 0; got " + std::to_string(o.threads));
  return o;
}

/// Reads frame FRAME (default: last) of FILE[:FRAME].
Frame read_init_frame(const std::string& spec) {
  std::string path = spec;
  long wanted = -1;
  const auto colon = spec.rfind(':');
  if (colon != std::string::npos && colon + 1 < spec.size() &&
      spec.find_first_not_of("0123456789-", colon + 1) == std::string::npos) {
    path = spec.substr(0, colon);
    wanted = std::stol(spec.substr(colon + 1));
  }
  auto reader = open_reader(path);
  std::vector<Frame> frames;
  std::optional<Frame> last;
  long index = 0, count = 0;
  while (auto record = reader->next()) {
    if (auto* f = std::get_if<Frame>(&*record)) {
      if (wanted < 0 || index == wanted) last = std::move(*f);
      ++index;
      ++count;
    }
  }
  if (!last)
    throw InputError(path + ": no frame " + (wanted < 0 ? std::string("at all") : std::to_string(wanted)) +
                     " (" + std::to_string(count) + " frames)");
  last->validate();
  return *last;
}

class Progress {
 public:
  Progress(bool enabled, double total_strain, std::int64_t total_steps, std::size_t grains)
      : m_enabled(enabled), m_total(total_strain), m_steps(total_steps), m_grains(grains) {
    m_start = m_last = std::chrono::steady_clock::now();
  }
  void update(double strain, std::int64_t step, std::int64_t first_step) {
    if (!m_enabled) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - m_last < std::chrono::milliseconds(500) && step < m_steps) return;
    m_last = now;
    const double seconds = std::chrono::duration<double>(now - m_start).count();
    const double rate = seconds > 0 ? double(step - first_step) / seconds : 0.0;
    const double left = rate > 0 ? double(m_steps - step) / rate : 0.0;
    const int width = 30, filled = static_cast<int>(width * std::min(1.0, strain / m_total));
    std::fprintf(stderr, "\r[%s%s] strain %.3f/%.3g  %.0f steps/s  %.0f s left   ",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), strain,
                 m_total, rate, left);
    if (step >= m_steps) std::fprintf(stderr, "\n");
  }

 private:
  bool m_enabled;
  double m_total;
  std::int64_t m_steps;
  std::size_t m_grains;
  std::chrono::steady_clock::time_point m_start, m_last;
};

void write_summary(const std::string& path, const std::string& journal, std::int64_t steps,
                   double seconds, std::size_t grains, double final_strain) {
  // Averages over the second half of the run's samples; gs-analyze rheology detects the
  // steady state properly and gives error bars.
  StreamReader reader(journal);
  std::vector<Observables> samples;
  while (auto r = reader.next())
    if (auto* o = std::get_if<Observables>(&*r)) samples.push_back(*o);
  double syy = 0, nu = 0, mu = 0;
  std::size_t count = 0;
  for (std::size_t k = samples.size() / 2; k < samples.size(); ++k, ++count) {
    syy += samples[k].pressure;
    nu += samples[k].solid_fraction;
    mu += -samples[k].stress[1] / samples[k].pressure;  // S = −σ_xy (docs/notation.md)
  }
  if (count) { syy /= double(count); nu /= double(count); mu /= double(count); }
  std::ofstream out(path);
  if (!out) throw InputError("cannot write --summary file " + path);
  out.precision(10);
  out << "{\n  \"steps\": " << steps << ",\n  \"wall_seconds\": " << seconds
      << ",\n  \"particle_steps_per_second\": " << (seconds > 0 ? double(steps) * double(grains) / seconds : 0)
      << ",\n  \"final_strain\": " << final_strain << ",\n  \"averaged_over\": \"second half of " << samples.size()
      << " samples\",\n  \"mean_sigma_yy\": " << syy << ",\n  \"mean_solid_fraction\": " << nu
      << ",\n  \"mean_effective_friction\": " << mu << "\n}\n";
}

int run(int argc, char** argv) {
  const auto parsed = parse(argc, argv);
  if (!parsed) return exit_ok;
  const Options& o = *parsed;
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const bool to_stdout = o.output == "-";
  const bool archive = !to_stdout && format_for(o.output) == Format::archive;
  const std::string journal = to_stdout ? "-" : archive ? o.output + ".journal" : o.output;
  const std::string checkpoint = o.output + ".checkpoint";
  if (o.resume && to_stdout) throw UsageError("--resume needs a file --output, not '-'");

  std::vector<std::int64_t> extra;
  std::optional<Simulation> sim;
  std::unique_ptr<StreamWriter> writer;
  if (o.resume) {
    if (!std::filesystem::exists(checkpoint))
      throw InputError("cannot resume: no checkpoint " + checkpoint);
    sim.emplace(Simulation::load_checkpoint(checkpoint, extra));
    if (extra.size() != 1) throw InputError(checkpoint + ": corrupt checkpoint schedule");
    truncate_stream(journal, static_cast<std::uint64_t>(extra[0]));
    writer = std::make_unique<StreamWriter>(journal, Parameters{}, true);
  } else {
    if (o.init.empty()) {
      sim.emplace(o.parameters);
    } else {
      Frame start;
      try {
        start = read_init_frame(o.init);
      } catch (const InputError& e) {
        throw InputError(std::string("--init: ") + e.what());
      }
      sim.emplace(o.parameters, start);
    }
    Parameters header = sim->parameters().to_parameters();
    header["version"] = granshear_version;
    header["command_line"] = join_command_line(argc, argv);
    header["threads"] = std::to_string(o.threads > 0 ? o.threads : omp_get_max_threads());
    header["init"] = o.init.empty() ? "random contact-free deposition" : o.init;
    header["time_step_absolute"] = show(sim->scales().dt);
    header["collision_time"] = show(sim->scales().collision_time);
    writer = std::make_unique<StreamWriter>(journal, header);
    writer->write(sim->frame());
    writer->write(sim->observe());
  }
  const auto& p = sim->parameters();
  // The start check bounds a binary contact (dt/t_c < 0.419); grains in a dense contact network
  // have faster modes, and sheared dense runs were measured to diverge from about 0.3 on
  // (docs/accuracy.md). Warn, because a run may still be short or dilute enough to survive.
  if (p.time_step > 0.2)
    std::cerr << "gs-sim: warning: dt/t_c = " << p.time_step
              << " is above 0.2; dense sheared packings diverge from about 0.3 (docs/accuracy.md)\n";
  const double strain_per_step = sim->scales().shear_rate * sim->scales().dt;
  auto interval = [&](double strain) {
    return std::max<std::int64_t>(1, std::llround(strain / strain_per_step));
  };
  const std::int64_t total = std::llround(std::ceil(p.strain / strain_per_step - 1e-9));
  const std::int64_t frame_every = interval(p.frame_every), observe_every = interval(p.observe_every),
                     checkpoint_every = interval(p.checkpoint_every);
  const bool checkpoints = !to_stdout;
  if (checkpoints && !o.resume) sim->save_checkpoint(checkpoint, {static_cast<std::int64_t>(writer->flush())});
  Progress progress(!o.quiet && isatty(STDERR_FILENO), p.strain, total, sim->size());
  const std::int64_t first_step = sim->step_count();
  const auto start = std::chrono::steady_clock::now();
  std::string failure;
  try {
    // Steps in batches up to the next output (or at most 256, for the progress bar): one
    // parallel region per batch.
    auto next = [&](std::int64_t s, std::int64_t every) { return (s / every + 1) * every; };
    while (sim->step_count() < total) {
      const std::int64_t now = sim->step_count();
      std::int64_t until = std::min({total, now + 256, next(now, frame_every), next(now, observe_every)});
      if (checkpoints) until = std::min(until, next(now, checkpoint_every));
      sim->advance(until - now);
      const std::int64_t s = sim->step_count();
      if (s % frame_every == 0 || s == total) writer->write(sim->frame());
      if (s % observe_every == 0 || s == total) writer->write(sim->observe());
      if (checkpoints && s % checkpoint_every == 0 && s < total)
        sim->save_checkpoint(checkpoint, {static_cast<std::int64_t>(writer->flush())});
      progress.update(sim->strain(), s, first_step);
    }
  } catch (const sim::Divergence& e) {
    failure = e.what();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writer->close();
  if (archive) {
    StreamReader reader(journal);
    ArchiveWriter out(o.output, reader.parameters());
    while (auto r = reader.next()) out.write(*r);
    out.close();
  }
  if (!o.summary.empty() && !to_stdout)
    write_summary(o.summary, archive ? journal : o.output, sim->step_count() - first_step, seconds,
                  sim->size(), sim->strain());
  if (checkpoints && failure.empty()) {
    std::filesystem::remove(checkpoint);
    if (archive) std::filesystem::remove(journal);
  } else if (archive) {
    std::filesystem::remove(journal);
  }
  if (!failure.empty())
    throw InputError(failure + "; every frame up to it is kept in " + o.output);
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) { return run_command("gs-sim", [&] { return run(argc, argv); }); }
