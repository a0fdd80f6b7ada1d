#include "run_driver.hpp"

#include "observables.hpp"
#include "text_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "archive.hpp"
#include "error.hpp"
#include "run.hpp"
#include "simulation.hpp"
#include "stream.hpp"
#include "trajectory.hpp"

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

/// The summary's JSON: averages over the second half of the run's samples (its journal);
/// gs-analyze rheology detects the steady state properly and gives error bars.
std::string summary_json(const std::string& journal, std::int64_t steps, double seconds, std::size_t grains,
                         double final_strain) {
  StreamReader reader(journal);
  std::vector<Observables> samples;
  while (auto r = reader.next())
    if (auto* o = std::get_if<Observables>(&*r)) samples.push_back(*o);
  double syy = 0, nu = 0, shear = 0;
  std::size_t count = 0;
  for (std::size_t k = samples.size() / 2; k < samples.size(); ++k, ++count) {
    syy += samples[k].pressure;
    nu += samples[k].solid_fraction;
    shear += -samples[k].stress[1];  // S = −σ_xy (docs/notation.md)
  }
  if (count) { syy /= double(count); nu /= double(count); shear /= double(count); }
  const double mu = count ? effective_friction(shear, syy) : 0.0;  // ⟨S⟩/⟨P⟩, as rheology's
  nlohmann::ordered_json j;
  j["steps"] = steps;
  j["wall_seconds"] = seconds;
  j["particle_steps_per_second"] = seconds > 0 ? double(steps) * double(grains) / seconds : 0.0;
  j["final_strain"] = final_strain;
  j["averaged_over"] = "second half of " + std::to_string(samples.size()) + " samples";
  j["mean_sigma_yy"] = syy;
  j["mean_solid_fraction"] = nu;
  j["mean_effective_friction"] = mu;
  return j.dump(2) + "\n";
}

/// The step intervals of the schedule: at least one step each.
struct Intervals {
  std::int64_t total, frame, observe, checkpoint;
};

Intervals intervals(const Simulation& sim, const OutputSchedule& schedule) {
  // In doubles first: a strain of 1e300, or a step of 1e-300, must not overflow the counts.
  constexpr double most_steps = 1e13;  // about a year of a small run
  const double strain_per_step = sim.scales().shear_rate * sim.scales().dt;
  const double total = std::ceil(sim.parameters().strain / strain_per_step - 1e-9);
  if (!(total >= 1.0 && total <= most_steps))
    throw ParameterError("strain", "a run of strain " + show(sim.parameters().strain) + " at " +
                                       show(strain_per_step) + " strain per step (gamma-dot dt) would take " +
                                       show(total) + " steps; it must take between 1 and 1e13");
  auto every = [&](double strain) {
    return static_cast<std::int64_t>(std::llround(std::clamp(strain / strain_per_step, 1.0, total)));
  };
  return {static_cast<std::int64_t>(total), every(schedule.frame_every), every(schedule.observe_every),
          every(schedule.checkpoint_every)};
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

namespace {

/// Splits FILE[:FRAME]; frame −1 is the last. Throws UsageError for a frame that is not a
/// non-negative integer.
std::pair<std::string, long> split_init(const std::string& spec) {
  const auto colon = spec.rfind(':');
  if (colon == std::string::npos || colon + 1 >= spec.size() ||
      spec.find_first_not_of("0123456789-+", colon + 1) != std::string::npos)
    return {spec, -1};
  const std::string text = spec.substr(colon + 1);
  errno = 0;
  char* end = nullptr;
  const long long frame = std::strtoll(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE || frame < 0 || frame > std::numeric_limits<long>::max())
    throw UsageError("--init " + spec + ": the frame must be an index >= 0; got '" + text + "'");
  return {spec.substr(0, colon), static_cast<long>(frame)};
}

/// An exclusive lock on a run's journal, taken before anything is truncated, so that a second
/// gs-sim on the same output stops at once instead of writing into the first one's files.
class JournalLock {
 public:
  explicit JournalLock(const std::string& journal) {
    m_created = !std::filesystem::exists(journal);
    m_fd = ::open(journal.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (m_fd < 0) throw InputError("cannot open " + journal + " for writing: " + std::strerror(errno));
    if (::flock(m_fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(m_fd);
      m_fd = -1;
      if (error == EWOULDBLOCK)
        throw InputError(journal + " is locked: another gs-sim is writing this output");
      throw InputError("cannot lock " + journal + ": " + std::strerror(error));
    }
  }
  ~JournalLock() {
    if (m_fd >= 0) ::close(m_fd);
  }
  /// Whether the journal did not exist before this run.
  bool created() const { return m_created; }
  JournalLock(const JournalLock&) = delete;
  JournalLock& operator=(const JournalLock&) = delete;

 private:
  int m_fd = -1;
  bool m_created = false;
};

/// Throws UsageError for a parameter given on the command line that differs from the run's.
void check_given(const Parameters& given, const RunParameters& run, const std::string& what) {
  for (const ParameterRow& row : run_parameter_table()) {
    const auto it = given.find(std::string(row.key));
    if (it == given.end()) continue;
    RunParameters probe = run;
    set_from_text(row, probe, it->second);
    if (text_of(row, probe) != text_of(row, run))
      throw UsageError("--" + flag_of(row.key) + " " + it->second + " differs from " + what + "'s " +
                       text_of(row, run) + "; " + what + " keeps its own");
  }
}

/// The parameters of a run from `start`: its number of grains and diameters are the frame's
/// (a value given for them must be the frame's own, as a replayed --config of such a run says).
SimParameters from_frame(SimParameters p, const Frame& start, const Parameters& given) {
  if (const auto it = given.find("grains"); it != given.end() && std::to_string(start.size()) != it->second)
    throw UsageError("--grains " + it->second + " differs from the " + std::to_string(start.size()) +
                     " grains of the --init frame");
  p.grains = static_cast<std::int64_t>(start.size());
  // A value given for what the frame decides must be the frame's own (to text precision).
  const auto frames_own = [&](const char* key, double value, double tolerance, const std::string& what) {
    if (!given.count(key)) return;
    if (!(std::abs(numeric_parameter(given, key, NAN) - value) <= tolerance * value))
      throw UsageError("--" + flag_of(key) + " " + given.at(key) + " differs from the --init frame's " + what + " " +
                       show(value) + ": " + (std::string(key) == "aspect_ratio" ? "the cell" : "the radii") +
                       " are the frame's");
  };
  if (!start.radius.empty()) {
    const auto [low, high] = std::minmax_element(start.radius.begin(), start.radius.end());
    frames_own("diameter_min", 2.0 * *low, 1e-12, "smallest diameter");
    frames_own("diameter_max", 2.0 * *high, 1e-12, "largest diameter");
    p.diameter_min = 2.0 * *low;
    p.diameter_max = 2.0 * *high;
    // The cell is the frame's too: its L / H at ν = 0.8 (the deposition's L = √(A/0.8 · L/H)).
    double area = 0.0;
    for (double r : start.radius) area += std::numbers::pi * r * r;
    const double aspect = 0.8 * start.box.length() * start.box.length() / area;
    frames_own("aspect_ratio", aspect, 1e-9, "cell, whose L / H at solid fraction 0.8 is");
    p.aspect_ratio = aspect;
  }
  return p;
}

}  // namespace

std::string init_path(const std::string& spec) { return split_init(spec).first; }

Frame read_init_frame(const std::string& spec) {
  const auto [path, wanted] = split_init(spec);
  // A running run's file ends wherever its writer is: its "last frame" is not the run's.
  if (held_by_a_writer(path))
    std::cerr << "gs-sim: warning: --init " << path << " is being written by a running gs-sim: "
              << "starting from the last frame written so far, not the run's last\n";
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
  if (!reader->problem().empty() && wanted < 0)
    std::cerr << "gs-sim: warning: --init " << path << " is incomplete (" << reader->problem()
              << "): starting from its last complete frame, " << index - 1 << "\n";
  last->validate();
  return *last;
}

namespace {

/// A run ready to step: its simulation, its journal writer and its output schedule.
struct Started {
  std::optional<Simulation> sim;
  std::unique_ptr<StreamWriter> writer;
  OutputSchedule schedule;
};

/// A journal that --resume may continue: the journal of the run in the checkpoint (the same
/// physics and seed) whose complete records, each under its checksum, reach exactly the size
/// the checkpoint recorded and end at or before its step, in a stream of this build's minor
/// version (the one it can append to). Anything else (another run's stream, a journal cut short
/// or damaged before that point) is refused, and both files are kept.
/// Returns the journal's run parameters (the schedule the run began with).
RunParameters check_journal(const std::string& journal, const std::string& checkpoint, const Simulation& sim,
                            std::uint64_t size) {
  StreamReader reader(journal);
  // Checked before anything is cut: the journal is continued by appending, which only a
  // stream of this build's minor version takes.
  if (reader.minor_version() != stream_minor_version)
    throw InputError(journal + ": a stream of minor version " + std::to_string(reader.minor_version()) +
                     ", which this build (version " + std::to_string(stream_minor_version) +
                     ") cannot continue; both are kept");
  const Parameters here = sim.parameters().to_parameters();
  RunParameters run;
  Parameters there;
  try {
    run = RunParameters::from_parameters(reader.parameters());
    there = run.physics.to_parameters();
  } catch (const InputError& e) {
    throw InputError(journal + ": not the journal of the run in " + checkpoint + " (" + e.what() +
                     "); both are kept");
  }
  for (const auto& [key, value] : here)
    if (const auto it = there.find(key); it == there.end() || it->second != value)
      throw InputError(journal + ": not the journal of the run in " + checkpoint + " (" + key + " = " +
                       (it == there.end() ? std::string("absent") : it->second) + " there, " + value +
                       " in the checkpoint); both are kept");
  std::int64_t last = -1;
  while (reader.good_bytes() < size) {
    const auto record = reader.next();
    if (!record) break;
    if (const auto* f = std::get_if<Frame>(&*record)) last = f->step;
    if (const auto* o = std::get_if<Observables>(&*record)) last = o->step;
  }
  if (reader.good_bytes() != size)
    throw InputError(journal + ": its complete records end at byte " + std::to_string(reader.good_bytes()) +
                     ", not at byte " + std::to_string(size) + " where the checkpoint " + checkpoint +
                     " left it" + (reader.problem().empty() ? std::string() : " (" + reader.problem() + ")") +
                     "; both are kept");
  if (last > sim.step_count())
    throw InputError(journal + ": records up to step " + std::to_string(last) + ", past the checkpoint's step " +
                     std::to_string(sim.step_count()) + "; both are kept");
  return run;
}

Started resume(const RunRequest& request, const std::string& journal, const std::string& checkpoint) {
  if (!std::filesystem::exists(checkpoint)) {
    // A run killed after writing its archive, between removing its checkpoint and its journal,
    // is complete: the journal left behind is a copy of it.
    if (journal != request.output && std::filesystem::exists(request.output)) {
      std::filesystem::remove(journal);
      throw InputError("nothing to resume: " + request.output + " is complete (no checkpoint " + checkpoint + ")");
    }
    throw InputError("cannot resume: no checkpoint " + checkpoint);
  }
  Started s;
  std::vector<std::int64_t> extra;
  s.sim.emplace(Simulation::load_checkpoint(checkpoint, extra));
  if (extra.size() != 1 || extra[0] < 0) throw InputError(checkpoint + ": corrupt checkpoint schedule");
  // The schedule is the journal's, as the run began, once the journal is known to be the run's.
  s.schedule = check_journal(journal, checkpoint, *s.sim, static_cast<std::uint64_t>(extra[0])).output;
  check_given(request.given, RunParameters{s.sim->parameters(), s.schedule}, "the resumed run");
  intervals(*s.sim, s.schedule);  // refuses a run that cannot be counted, before any change
  truncate_stream(journal, static_cast<std::uint64_t>(extra[0]));
  s.writer = std::make_unique<StreamWriter>(journal, Parameters{}, StreamWriter::Mode::append);
  return s;
}

/// The derived values a --config file states must be the run's own: a file that says
/// time_step_absolute = 0.001 means a run at that step, not the one time_step gives.
void check_derived(const RunRequest& request, const ContactScales& scales) {
  for (const auto& [key, text] : request.derived) {
    const double actual = key == "collision_time" ? scales.collision_time : scales.dt;
    char* end = nullptr;
    const double stated = std::strtod(text.c_str(), &end);
    const bool parsed = !text.empty() && end && *end == '\0' && std::isfinite(stated);
    if (!parsed || std::abs(stated - actual) > 1e-9 * std::abs(actual))
      throw InputError("--config " + request.config + ": " + key + " = " + text + " contradicts this run's " +
                       show(actual) + " (derived from time_step and the lightest pair: set time_step instead)");
  }
}

Started start(const RunRequest& request, const std::string& journal) {
  Started s;
  s.schedule = request.parameters.output;
  if (request.init.empty()) {
    s.sim.emplace(request.parameters.physics);
  } else {
    Frame first;
    try {
      first = read_init_frame(request.init);
    } catch (const InputError& e) {
      throw InputError(std::string("--init: ") + e.what());
    }
    s.sim.emplace(from_frame(request.parameters.physics, first, request.given), first);
  }
  intervals(*s.sim, s.schedule);  // refuses a run that cannot be counted, before any output
  check_derived(request, s.sim->scales());
  Parameters header = RunParameters{s.sim->parameters(), s.schedule}.to_parameters();
  for (const auto& [k, v] : request.provenance) header[k] = v;
  header["init"] = request.init.empty() ? no_init : request.init;
  header["time_step_absolute"] = show(s.sim->scales().dt);
  header["collision_time"] = show(s.sim->scales().collision_time);
  s.writer = std::make_unique<StreamWriter>(journal, header);
  s.writer->write(s.sim->frame());
  s.writer->write(s.sim->observe());
  return s;
}

/// Refuses a --summary file that could not be written, before the run rather than after it.
void check_writable(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  const std::string directory = parent.empty() ? "." : parent.string();
  if (std::filesystem::exists(path) ? ::access(path.c_str(), W_OK) != 0 : ::access(directory.c_str(), W_OK) != 0)
    throw InputError("cannot write --summary file " + path + ": " + std::strerror(errno));
  if (std::filesystem::is_directory(path)) throw InputError("cannot write --summary file " + path + ": a directory");
}

}  // namespace

void run(const RunRequest& request) {
  const std::string& output = request.output;
  const bool to_stdout = output == "-";
  const bool archive = !to_stdout && format_for(output) == Format::archive;
  const std::string journal = to_stdout ? "-" : archive ? output + ".journal" : output;
  const std::string checkpoint = to_stdout ? "" : output + ".checkpoint";
  if (request.resume && to_stdout) throw UsageError("--resume needs a file --output, not '-'");
  // Every output against every input and every other output, the run's own files included.
  refuse_same_files({{"--config", request.config}, {"--init", request.init.empty() ? "" : init_path(request.init)}},
                    {{"--output", output},
                     {"checkpoint", checkpoint},
                     {"journal", journal == output ? "" : journal},
                     {"--summary", request.summary}});
  if (!request.summary.empty() && !to_stdout) check_writable(request.summary);
  if (archive) (void)ArchiveWriter::resolve_target(output);  // a device or a directory: before the run
  // Another run's checkpoint or killed journal as a stream output (its lock, if it runs, is
  // the journal lock's to find).
  if (!archive && !to_stdout && !request.resume)
    if (const std::string owner = run_file_kind(output_target(output).path, false); !owner.empty())
      throw InputError(output + " is " + owner + ": writing it would lose that run; give another name");
  std::optional<JournalLock> lock;
  if (!to_stdout) lock.emplace(journal);
  Started started;
  try {
    if (!request.resume && !request.force && std::filesystem::exists(checkpoint))
      throw InputError(checkpoint + " exists: " + output + " is a killed run; --resume continues it, "
                       "--force starts a new run over it");
    started = request.resume ? resume(request, journal, checkpoint) : start(request, journal);
  } catch (...) {
    if (lock && lock->created()) std::filesystem::remove(journal);  // nothing of ours stays
    throw;
  }
  auto& sim = started.sim;
  auto& writer = started.writer;
  const OutputSchedule& schedule = started.schedule;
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
    // A diverged run is kept, and says so: readers report it as incomplete (info, analyses).
    if (!failure.empty()) out.note_incomplete(failure);
    out.close();
  }
  std::string summary;
  if (!request.summary.empty() && !to_stdout)
    summary = summary_json(journal, sim->step_count() - first_step, seconds, sim->size(), sim->strain());
  // The run is over, ended or diverged: its checkpoint (and an archive's journal, now in the
  // archive) would only make the next run on this output look killed. What fails after this
  // point (the summary's file) loses nothing of the run.
  if (!checkpoint.empty()) std::filesystem::remove(checkpoint);
  if (archive) std::filesystem::remove(journal);
  if (!summary.empty()) {
    try {
      write_text_file(request.summary, summary);  // whole or not at all
    } catch (const InputError& e) {
      throw InputError(std::string("--summary: ") + e.what());
    }
  }
  if (!failure.empty()) throw InputError(failure + "; every frame up to it is kept in " + output);
}

}  // namespace gs::sim
