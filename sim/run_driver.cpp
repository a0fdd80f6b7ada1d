#include "run_driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "archive.hpp"
#include "error.hpp"
#include "simulation.hpp"
#include "stream.hpp"

namespace gs::sim {

namespace {

class Progress {
 public:
  Progress(bool enabled, double total_strain, std::int64_t total_steps)
      : m_enabled(enabled), m_total(total_strain), m_steps(total_steps) {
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
  std::chrono::steady_clock::time_point m_start, m_last;
};

/// Averages over the second half of the run's samples; gs-analyze rheology detects the steady
/// state properly and gives error bars.
void write_summary(const std::string& path, const std::string& journal, std::int64_t steps,
                   double seconds, std::size_t grains, double final_strain) {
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
  nlohmann::ordered_json j;
  j["steps"] = steps;
  j["wall_seconds"] = seconds;
  j["particle_steps_per_second"] = seconds > 0 ? double(steps) * double(grains) / seconds : 0.0;
  j["final_strain"] = final_strain;
  j["averaged_over"] = "second half of " + std::to_string(samples.size()) + " samples";
  j["mean_sigma_yy"] = syy;
  j["mean_solid_fraction"] = nu;
  j["mean_effective_friction"] = mu;
  std::ofstream out(path);
  if (!out) throw InputError("cannot write --summary file " + path);
  out << j.dump(2) << "\n";
  out.close();
  if (!out) throw InputError("cannot write --summary file " + path);
}

/// The step intervals of the schedule: at least one step each.
struct Intervals {
  std::int64_t total, frame, observe, checkpoint;
};

Intervals intervals(const Simulation& sim, const OutputSchedule& schedule) {
  const double strain_per_step = sim.scales().shear_rate * sim.scales().dt;
  auto every = [&](double strain) { return std::max<std::int64_t>(1, std::llround(strain / strain_per_step)); };
  return {std::llround(std::ceil(sim.parameters().strain / strain_per_step - 1e-9)), every(schedule.frame_every),
          every(schedule.observe_every), every(schedule.checkpoint_every)};
}

/// Steps in batches up to the next output (or at most 256, for the progress bar): one parallel
/// region per batch. Returns the divergence's message, or an empty string.
std::string step_to_the_end(Simulation& sim, StreamWriter& writer, const Intervals& every,
                            const std::string& checkpoint, Progress& progress) {
  const bool checkpoints = !checkpoint.empty();
  const std::int64_t first_step = sim.step_count();
  auto next = [](std::int64_t s, std::int64_t interval) { return (s / interval + 1) * interval; };
  try {
    while (sim.step_count() < every.total) {
      const std::int64_t now = sim.step_count();
      std::int64_t until = std::min({every.total, now + 256, next(now, every.frame), next(now, every.observe)});
      if (checkpoints) until = std::min(until, next(now, every.checkpoint));
      sim.advance(until - now);
      const std::int64_t s = sim.step_count();
      if (s % every.frame == 0 || s == every.total) writer.write(sim.frame());
      if (s % every.observe == 0 || s == every.total) writer.write(sim.observe());
      if (checkpoints && s % every.checkpoint == 0 && s < every.total)
        sim.save_checkpoint(checkpoint, {static_cast<std::int64_t>(writer.flush())});
      progress.update(sim.strain(), s, first_step);
    }
  } catch (const Divergence& e) {
    return e.what();
  }
  return {};
}

}  // namespace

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
  std::optional<Frame> last;
  long index = 0;
  while (auto record = reader->next()) {
    if (auto* f = std::get_if<Frame>(&*record)) {
      if (wanted < 0 || index == wanted) last = std::move(*f);
      ++index;
    }
  }
  if (!last)
    throw InputError(path + ": no frame " + (wanted < 0 ? std::string("at all") : std::to_string(wanted)) +
                     " (" + std::to_string(index) + " frames)");
  last->validate();
  return *last;
}

void run(const RunRequest& request) {
  const std::string& output = request.output;
  const bool to_stdout = output == "-";
  const bool archive = !to_stdout && format_for(output) == Format::archive;
  const std::string journal = to_stdout ? "-" : archive ? output + ".journal" : output;
  const std::string checkpoint = to_stdout ? "" : output + ".checkpoint";
  if (request.resume && to_stdout) throw UsageError("--resume needs a file --output, not '-'");

  std::optional<Simulation> sim;
  std::unique_ptr<StreamWriter> writer;
  OutputSchedule schedule = request.parameters.output;
  if (request.resume) {
    if (!std::filesystem::exists(checkpoint)) throw InputError("cannot resume: no checkpoint " + checkpoint);
    std::vector<std::int64_t> extra;
    sim.emplace(Simulation::load_checkpoint(checkpoint, extra));
    if (extra.size() != 1) throw InputError(checkpoint + ": corrupt checkpoint schedule");
    // The schedule is the journal's, as the run began.
    schedule = RunParameters::from_parameters(StreamReader(journal).parameters()).output;
    truncate_stream(journal, static_cast<std::uint64_t>(extra[0]));
    writer = std::make_unique<StreamWriter>(journal, Parameters{}, true);
  } else {
    if (request.init.empty()) {
      sim.emplace(request.parameters.physics);
    } else {
      Frame start;
      try {
        start = read_init_frame(request.init);
      } catch (const InputError& e) {
        throw InputError(std::string("--init: ") + e.what());
      }
      sim.emplace(request.parameters.physics, start);
    }
    Parameters header = RunParameters{sim->parameters(), schedule}.to_parameters();
    for (const auto& [k, v] : request.provenance) header[k] = v;
    header["init"] = request.init.empty() ? "random contact-free deposition" : request.init;
    header["time_step_absolute"] = show(sim->scales().dt);
    header["collision_time"] = show(sim->scales().collision_time);
    writer = std::make_unique<StreamWriter>(journal, header);
    writer->write(sim->frame());
    writer->write(sim->observe());
  }
  // The start check bounds a binary contact (dt/t_c < 0.419); grains in a dense contact network
  // have faster modes, and sheared dense runs were measured to diverge from about 0.3 on
  // (docs/accuracy.md). Warn, because a run may still be short or dilute enough to survive.
  if (sim->parameters().time_step > 0.2)
    std::cerr << "gs-sim: warning: dt/t_c = " << sim->parameters().time_step
              << " is above 0.2; dense sheared packings diverge from about 0.3 (docs/accuracy.md)\n";
  const Intervals every = intervals(*sim, schedule);
  if (!checkpoint.empty() && !request.resume)
    sim->save_checkpoint(checkpoint, {static_cast<std::int64_t>(writer->flush())});
  Progress progress(request.progress, sim->parameters().strain, every.total);
  const std::int64_t first_step = sim->step_count();
  const auto start = std::chrono::steady_clock::now();
  const std::string failure = step_to_the_end(*sim, *writer, every, checkpoint, progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writer->close();
  if (archive) {
    StreamReader reader(journal);
    ArchiveWriter out(output, reader.parameters());
    while (auto r = reader.next()) out.write(*r);
    out.close();
  }
  if (!request.summary.empty() && !to_stdout)
    write_summary(request.summary, journal, sim->step_count() - first_step, seconds, sim->size(), sim->strain());
  if (!checkpoint.empty() && failure.empty()) {
    std::filesystem::remove(checkpoint);
    if (archive) std::filesystem::remove(journal);
  } else if (archive) {
    std::filesystem::remove(journal);
  }
  if (!failure.empty()) throw InputError(failure + "; every frame up to it is kept in " + output);
}

}  // namespace gs::sim
