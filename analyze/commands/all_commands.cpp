// gs-analyze all: every per-run analysis of a campaign (rheology, tessellate, correlate,
// persistence, profile, clusters with lasting bonds and voids, clusters with tensile bonds,
// network) in one read of the run's frames (docs/performance.md, "One read per run").
#include <iomanip>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <iostream>
#include <mutex>
#include <set>

#include "archive.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "error.hpp"
#include "frame_pipeline.hpp"
#include "options.hpp"
#include "reports.hpp"
#include "rheology_report.hpp"
#include "run.hpp"
#include "run_input.hpp"
#include "text_file.hpp"

namespace gs::analyze {

namespace {

struct AllOptions {
  long max_lag = 0;
  double duration = 1.0, threshold = 0.5;
  std::string tessellation_output;
};

/// The analyses of one run and what one pass over its frames gives each. Every analysis gets
/// exactly the frames, and every tessellation the start, that its own command gives it, so that
/// each report is the command's to the byte: the tessellation of every frame (tessellate, whose
/// ν_i correlate then uses) starts from the first frame, the one of the steady frames (correlate's
/// cells, the voids) from the first steady frame, as the commands' pools do.
class RunAnalyses {
 public:
  RunAnalyses(Run& run, const Rheology& rheology, const AllOptions& o, unsigned workers)
      : m_run(run), m_rheology(rheology), m_start(rheology.steady_strain), m_cells(0.0, workers),
        m_steady_cells(0.0, workers),
        m_correlation(LocalSolidFractionCorrelation::Method::fft, 0.25, 10.0),
        m_persistence(static_cast<std::size_t>(o.max_lag)),
        m_profile(checked_rate(run), FlowProfile::Options{}),
        m_lasting(BondRule::lasting, o.duration, 10), m_tensile(BondRule::tensile, 1.0, 10), m_voids(o.threshold),
        m_network(checked_rate(run), friction_limit(run.parameters(), std::nullopt, std::nullopt, "", m_friction_law),
                  NetworkAnalysis::Options{}),
        m_workers(workers) {
    // The first steady frame fixes the correlation's grid and starts the steady tessellations,
    // before frames are computed in parallel.
    if (auto first = run.first_frame_from(m_start))
      m_correlation.terms(*first, [&]() -> const RadicalTessellation& { return m_steady_cells.compute(*first, 0); });
  }

  void pass(TrajectoryWriter* writer);
  /// The reports, each as its command prints it (JSON and a newline), by part.
  std::vector<std::pair<std::string, std::string>> reports();

 private:
  struct Found {
    TessellatedFrame cells;
    bool steady = false;
    LocalSolidFractionCorrelation::Terms correlation;
    std::optional<VoidRegions::Found> voids;
    std::optional<PeriodicComponents> tensile;
    NetworkFrame network;  ///< contacts 0: a frame without contacts (left out)
  };
  static double checked_rate(const Run& run) {
    if (!std::isfinite(run.shear_rate()))
      throw InputError(run.source() + ": its parameters give no inertial_number: the shear rate is unknown");
    return run.shear_rate();
  }
  Found compute(Frame& frame, unsigned worker);
  void consume(Record& record, std::optional<Found>& found);

  Run& m_run;
  Rheology m_rheology;
  double m_start;
  TessellationPool m_cells, m_steady_cells;
  TessellationStatistics m_tessellation;
  LocalSolidFractionCorrelation m_correlation;
  ContactPersistence m_persistence;
  FlowProfile m_profile;
  ContactClusters m_lasting, m_tensile;
  VoidRegions m_voids;
  std::string m_friction_law;
  NetworkAnalysis m_network;
  unsigned m_workers;
  std::size_t m_steady_frames = 0, m_without_contacts = 0;
  std::mutex m_rdf_lock;
  std::set<std::int64_t> m_rdf_steps;
  TrajectoryWriter* m_writer = nullptr;
};

RunAnalyses::Found RunAnalyses::compute(Frame& frame, unsigned worker) {
  Found f;
  f.cells = tessellated_frame(m_cells.compute(frame, worker));
  f.steady = frame.strain >= m_start;
  if (!f.steady) return f;
  frame.local_solid_fraction = f.cells.solid_fractions;  // correlate reads them from tessellate's output
  const RadicalTessellation& cells = m_steady_cells.compute(frame, worker);
  f.correlation = m_correlation.terms(frame, [&]() -> const RadicalTessellation& { return cells; });
  f.voids = m_voids.find(frame, cells);
  f.tensile = m_tensile.network(frame);
  if (frame.contacts.size() > 0) {
    bool pair_correlation;
    {
      const std::lock_guard<std::mutex> hold(m_rdf_lock);
      pair_correlation = m_rdf_steps.count(frame.step) > 0;
    }
    try {
      f.network = m_network.measure(frame, pair_correlation);
    } catch (const InputError& e) {
      throw InputError(m_run.source() + ": " + e.what());
    }
  }
  return f;
}

void RunAnalyses::consume(Record& record, std::optional<Found>& found) {
  if (found) {
    Frame& frame = std::get<Frame>(record);
    m_tessellation.add(found->cells);
    frame.local_solid_fraction = std::move(found->cells.solid_fractions);
    if (!found->steady) {
      m_lasting.prime(frame);
      m_tensile.prime(frame);
    } else {
      m_correlation.add(found->correlation, frame.strain);
      m_persistence.add(frame);
      m_profile.add(frame);
      if (m_lasting.add(frame, std::nullopt)) m_voids.add(std::move(*found->voids));
      m_tensile.add(frame, std::move(found->tensile));
      if (found->network.contacts == 0)
        ++m_without_contacts;
      else
        m_network.add(std::move(found->network));
    }
  }
  if (m_writer) m_writer->write(record);
}

void RunAnalyses::pass(TrajectoryWriter* writer) {
  m_writer = writer;
  FrameProgress progress(m_run.reader());
  const std::size_t rdf_every = m_network.options().rdf_every;
  map_frames<Found>(
      m_run.reader(), m_workers, [&](Frame& frame, unsigned worker) { return compute(frame, worker); },
      [&](Record& record, std::optional<Found>& found) {
        progress.tick(record);
        consume(record, found);
      },
      [&](const Frame& frame) {
        // Called in the trajectory's order: g(r) from every rdf_every-th steady frame, as the
        // network command chooses them.
        if (frame.strain >= m_start) {
          const std::lock_guard<std::mutex> hold(m_rdf_lock);
          if (m_steady_frames++ % rdf_every == 0) m_rdf_steps.insert(frame.step);
        }
        return true;
      });
  report_tail(m_run.reader());
  if (m_tessellation.frames() == 0) throw InputError(m_run.source() + ": no frame to analyse");
  if (m_profile.frames() > 0) m_profile.finish();
  if (m_profile.frames() >= 2) m_rheology.take_flow(m_profile);
  m_lasting.finish();
  m_tensile.finish();
  const std::string& source = m_run.source();
  if (m_lasting.frames_without_history() > 0)
    std::cerr << "gs-analyze: note: " << source << ": clusters: left out the first " << m_lasting.frames_without_history()
              << " frame(s) analysed, less than --duration after the run's first frame (their lasting bonds are unknown)\n";
  if (m_without_contacts > 0)
    std::cerr << "gs-analyze: note: " << source << ": network: left out " << m_without_contacts
              << " frame(s) without contacts\n";
  if (!m_network.limit().known())
    std::cerr << "gs-analyze: note: " << source << ": network: friction law " << m_friction_law
              << "; the mobilisation is not measured\n";
}

std::vector<std::pair<std::string, std::string>> RunAnalyses::reports() {
  const std::string source = m_run.source(), basis = "the steady state rheology detects";
  auto no_frames = [&](const char* what) {
    return InputError(source + ": no steady frame for " + what + " (from strain " + show(m_start) + ")");
  };
  if (m_profile.frames() == 0 || m_lasting.frames().empty() || m_network.frames() == 0) throw no_frames("the frame analyses");
  try {
    m_persistence.compute();
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  if (m_persistence.dropped_frames())
    std::cerr << "gs-analyze: note: " << source << ": persistence: left out the last " << m_persistence.dropped_frames()
              << " frame(s), off the even time spacing\n";
  if (m_persistence.too_coarse())
    std::cerr << "gs-analyze: warning: " << source << ": persistence: frames coarser than the "
              << ContactPersistence::needed_interval << " of strain that P(D) needs: D_p comes out biased upwards\n";
  std::vector<std::pair<std::string, std::string>> out;
  auto put = [&](const char* part, const Json& json) { out.emplace_back(part, json.str() + "\n"); };
  out.emplace_back("rheology", rheology_json(m_rheology) + "\n");
  put("tessellate", tessellate_json(m_tessellation.summary()));
  put("correlate", correlate_json(m_correlation.summary(), basis, "fft"));
  Json persistence;
  persistence.objects("runs", {persistence_json(source, m_persistence.summary(0.05), basis)});
  put("persistence", persistence);
  put("profile", profile_json(source, m_profile, m_start, m_run.shear_rate()));
  const ClusterSummary lasting = m_lasting.summary(), tensile = m_tensile.summary();
  std::cerr << no_plateau_warning(source, "clusters", lasting.without_plateau())
            << no_plateau_warning(source, "tensile clusters", tensile.without_plateau());
  put("clusters", clusters_json(source, m_lasting, lasting, &m_voids, true));
  put("tensile", clusters_json(source, m_tensile, tensile, nullptr, false));
  const NetworkRun network{source, basis, m_friction_law, m_without_contacts, false};
  put("network", network_json(network, m_network, m_network.summary(), false));
  return out;
}

/// A few lines from the reports: what a person running `all` by hand looks at first.
void print_summary(const std::vector<std::pair<std::string, std::string>>& parts) {
  std::map<std::string, nlohmann::json> r;
  for (const auto& [part, text] : parts) r[part] = nlohmann::json::parse(text);
  auto pm = [](const nlohmann::json& e) {
    std::ostringstream t;
    t << std::setprecision(4) << (e["mean"].is_number() ? e["mean"].get<double>() : NAN) << " ± " << std::setprecision(2)
      << (e["error"].is_number() ? e["error"].get<double>() : NAN);
    return t.str();
  };
  auto scale = [](const nlohmann::json& fit) {
    return fit["holds"].get<bool>() ? brief(fit["scale"].get<double>()) : std::string("no fit");
  };
  const auto& rh = r["rheology"];
  std::cout << "source        " << rh["source"].get<std::string>() << "\n"
            << "steady from   strain " << brief(rh["steady_from_strain"].get<double>()) << ": "
            << rh["verdict"].get<std::string>() << ", " << rh["flow_state"].get<std::string>() << "\n"
            << "nu            " << pm(rh["solid_fraction"]) << "\n"
            << "mu*           " << pm(rh["effective_friction"]) << "\n"
            << "z             " << pm(rh["coordination"]) << "\n"
            << "L_c           " << scale(r["correlate"]["correlation_length"]) << "\n"
            << "D_p           " << scale(r["persistence"]["runs"][0]["persistence_strain"]) << "\n"
            << "lasting size  " << pm(r["clusters"]["mass_weighted_size"]) << " grains\n"
            << "a_n           " << pm(r["network"]["anisotropy"]["a_n"]) << "\n";
}

}  // namespace

int all(int argc, char** argv) {
  po::options_description options("options");
  std::string input, reports;
  AllOptions o;
  long threads = 0;
  options.add_options()("input", po::value(&input)->required(), "an archive (*.h5)")(
      "max-lag", po::value(&o.max_lag), "persistence: largest lag in frames (default: half the frames)")(
      "duration", po::value(&o.duration), "clusters: strain a contact must last to bond (default 1)")(
      "void-threshold", po::value(&o.threshold), "clusters: a void cell has local nu_i below this (default 0.5)")(
      "tessellation-output,o", po::value(&o.tessellation_output), "write the frames with nu_i (as tessellate -o)")(
      "reports", po::value(&reports), "write each report to BASE.PART.json (PART: rheology, tessellate, ...)")(
      "threads", po::value(&threads)->default_value(0), "frames analysed at once (0: every core)")(
      "json", "print the reports as one JSON object, by part");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parse(argc, argv, "gs-analyze all RUN.h5 [--reports BASE] [-o TESS.h5] [--json]\n\n"
                         "Every per-run analysis of a campaign in one read of the run's frames, each "
                         "report the one its command prints: rheology; tessellate; correlate (fft); "
                         "persistence; profile; clusters --bond lasting --labels with voids; clusters "
                         "--bond tensile --no-voids; network; the frame analyses from the steady state "
                         "rheology detects.",
             options, positional, vm))
    return exit_ok;
  if (o.max_lag < 0) throw UsageError("--max-lag must be >= 0 (0: half the frames); got " + std::to_string(o.max_lag));
  Run run(input);
  if (!run.is_archive())
    throw UsageError(run.source() + ": all reads an archive (its observables first, then every frame once); "
                     "pack a stream first (gs-analyze pack RUN -o RUN.h5)");
  std::vector<NamedFile> outputs{{"--tessellation-output", o.tessellation_output}};
  if (!reports.empty())
    for (const char* part : {"rheology", "tessellate", "correlate", "persistence", "profile", "clusters", "tensile", "network"})
      outputs.push_back({"report", reports + "." + part + ".json"});
  refuse_same_files({{"RUN", input}}, outputs);
  std::unique_ptr<TrajectoryWriter> writer;
  if (!o.tessellation_output.empty()) {
    writer = open_writer(o.tessellation_output, format_for(o.tessellation_output), run.parameters());
  }
  RunAnalyses analyses(run, observed_rheology(run), o, worker_count(threads));
  analyses.pass(writer.get());
  if (writer) {
    if (!run.problem().empty()) writer->note_incomplete(run.source() + ": " + run.problem());
    writer->close();
  }
  const auto parts = analyses.reports();
  if (!reports.empty())
    for (const auto& [part, text] : parts) write_text_file(reports + "." + part + ".json", text);
  if (vm.count("json")) {
    nlohmann::ordered_json merged = nlohmann::ordered_json::object();
    for (const auto& [part, text] : parts) merged[part] = nlohmann::ordered_json::parse(text);
    std::cout << merged.dump(2) << "\n";
  } else if (reports.empty()) {
    print_summary(parts);
  }
  return exit_ok;
}

}  // namespace gs::analyze
