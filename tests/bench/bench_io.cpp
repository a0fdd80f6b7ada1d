// Archive input and output beside the analysis kernels, on the same frames in one run
// (docs/performance.md, "Archive input and output").
//
//   bench_io WORK ARCHIVE...
//   bench_io --over ARCHIVE
//
// For the last frame of each ARCHIVE (a dense sheared state, tests/bench/io_bench.sh prepares
// them), prints per frame, best of a few rounds: writing it to an archive in WORK (the default
// layout, the compressed one and the layout of archives before 2026-12-17) and to a stream,
// reading it back from each, and every analysis kernel on it; then the ratio of reading plus
// writing a frame (default layout) to its tessellation. With --over, the time of reading every
// frame of ARCHIVE and of the in-process kernels (tessellation; correlation on it) over them:
// the baselines of the whole commands (tests/bench/io_bench.sh).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "archive.hpp"
#include "best_of.hpp"
#include "cli.hpp"
#include "clusters.hpp"
#include "correlation.hpp"
#include "persistence.hpp"
#include "profile.hpp"
#include "stream.hpp"
#include "tessellation.hpp"

namespace {

using namespace gs;
using Clock = std::chrono::steady_clock;

using bench::best_of;

/// `copies` frames: the frame at successive steps and strains (the same grains and contacts).
std::vector<Frame> series(const Frame& frame, int copies) {
  std::vector<Frame> out(static_cast<std::size_t>(copies), frame);
  for (int k = 0; k < copies; ++k) {
    out[k].step = frame.step + k;
    out[k].strain = frame.strain + 0.01 * k;
  }
  return out;
}

/// Raw bytes of a frame as stored: positions, velocities, spins and the contact rows.
double raw_bytes(const Frame& f) {
  return double(f.size()) * (16 + 16 + 8) + double(f.contacts.size()) * (8 + 8 + 8 + 8);
}

struct Layout {
  const char* name;
  ArchiveLayout layout;
};

}  // namespace

/// Reading and the kernels over every frame of one archive, frame by frame, each timed on its
/// own (seconds): the baselines of the whole commands.
int over(const std::string& path) {
  ArchiveReader reader(path);
  analyze::RadicalTessellation tessellation;
  double read = 0, tessellate = 0, correlate = 0;
  for (std::size_t k = 0; k < reader.frame_count(); ++k) {
    const auto t0 = Clock::now();
    const Frame f = reader.read_frame(k);
    const auto t1 = Clock::now();
    tessellation.compute(f);
    const auto t2 = Clock::now();
    analyze::SolidFractionCorrelation c(0.25, 10.0);
    const auto& nu = tessellation.solid_fractions();
    c.add(f, [&](Vec2 r) { return nu[tessellation.locate(r)]; });
    const auto t3 = Clock::now();
    read += std::chrono::duration<double>(t1 - t0).count();
    tessellate += std::chrono::duration<double>(t2 - t1).count();
    correlate += std::chrono::duration<double>(t3 - t2).count();
  }
  std::printf("in process, %zu frames of %zu grains: reading %.3f s, tessellation %.3f s, "
              "tessellation + correlation %.3f s\n",
              reader.frame_count(), reader.grain_count(), read, tessellate, tessellate + correlate);
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: bench_io WORK ARCHIVE... | bench_io --over ARCHIVE\n";
    return 2;
  }
  keep_freed_memory();  // as the commands do
  if (std::string(argv[1]) == "--over") return over(argv[2]);
  const std::string work = argv[1];
  std::filesystem::create_directories(work);
  const std::vector<Layout> layouts = {
      {"default", ArchiveLayout{}},
      {"compressed", ArchiveLayout{.compress = true}},
      {"before", ArchiveLayout{.contact_rows = 1, .observable_rows = 256, .compress = true}},
  };
  std::printf("%-8s %-9s %-26s %12s %10s\n", "N", "contacts", "what", "ms/frame", "MB/s");
  for (int a = 2; a < argc; ++a) {
    ArchiveReader source(argv[a]);
    const Frame frame = source.read_frame(source.frame_count() - 1);
    const std::size_t n = frame.size();
    const int copies = n >= 200000 ? 3 : n >= 10000 ? 10 : 50;
    const int rounds = n >= 200000 ? 2 : 3;
    const auto frames = series(frame, copies);
    const double bytes = raw_bytes(frame);
    auto row = [&](const std::string& what, double seconds_per_frame, bool rate) {
      std::printf("%-8zu %-9zu %-26s %12.3f", n, frame.contacts.size(), what.c_str(), 1e3 * seconds_per_frame);
      if (rate) std::printf(" %10.0f", bytes / seconds_per_frame / 1e6);
      std::printf("\n");
      std::fflush(stdout);
    };
    double read_default = 0, write_default = 0;
    for (const Layout& l : layouts) {
      // A chunk per contact is slow to write: two frames, once, and not at the largest N.
      const bool old = l.layout.contact_rows == 1;
      if (old && n >= 100000) continue;
      const int count = old ? 2 : copies, tries = old ? 1 : rounds;
      const std::string path = work + "/bench_" + l.name + ".h5";
      const double write = best_of(tries, [&] {
                             ArchiveWriter w(path, source.parameters(), l.layout);
                             for (int k = 0; k < count; ++k) w.write(frames[k]);
                             w.close();
                           }) / count;
      const double read = best_of(tries, [&] {  // the file is in the page cache: no disk
                            ArchiveReader r(path);
                            for (std::size_t k = 0; k < r.frame_count(); ++k) {
                              const Frame got = r.read_frame(k);
                              if (got.size() != n) std::abort();
                            }
                          }) / count;
      row(std::string("archive write, ") + l.name, write, true);
      std::printf("%-8zu %-9zu %-26s %12.3f   (bytes on disk / raw bytes)\n", n, frame.contacts.size(),
                  (std::string("size, ") + l.name).c_str(),
                  double(std::filesystem::file_size(path)) / (count * bytes));
      row(std::string("archive read, ") + l.name, read, true);
      if (l.name == std::string("default")) {
        read_default = read;
        write_default = write;
      }
      std::filesystem::remove(path);
    }
    {
      const std::string path = work + "/bench.gs";
      const double write = best_of(rounds, [&] {
                             StreamWriter w(path, source.parameters());
                             for (const auto& f : frames) w.write(f);
                             w.close();
                           }) / copies;
      const double read = best_of(rounds, [&] {
                            StreamReader r(path);
                            while (auto record = r.next())
                              if (std::get<Frame>(*record).size() != n) std::abort();
                          }) / copies;
      row("stream write", write, true);
      row("stream read", read, true);
      std::filesystem::remove(path);
    }
    analyze::RadicalTessellation tessellation;
    tessellation.compute(frame);  // the margin of this frame, found once
    const double tessellate = best_of(rounds, [&] { tessellation.compute(frame); });
    row("tessellation", tessellate, false);
    const auto& nu = tessellation.solid_fractions();
    row("correlation, fft d/4", best_of(rounds, [&] {
          analyze::SolidFractionCorrelation c(0.25, 10.0);
          c.add(frame, [&](Vec2 r) { return nu[tessellation.locate(r)]; });
        }), false);
    row("correlation, grains", best_of(rounds, [&] {
          analyze::GrainCorrelation c(0.1, 10.0);
          c.add(frame, nu);
        }), false);
    row("clusters (contacts)", best_of(rounds, [&] {
          analyze::ContactClusters c(analyze::BondRule::contact);
          c.add(frame);
        }), false);
    row("voids (on the cells)", best_of(rounds, [&] {
          analyze::VoidRegions v(0.5);
          v.add(frame, tessellation);
        }), false);
    row("profile", best_of(rounds, [&] {
          analyze::FlowProfile p(0.1, {});
          p.add(frame);
        }), false);
    row("persistence (add a frame)", best_of(rounds, [&] {
          analyze::ContactPersistence p;
          for (const auto& f : frames) p.add(f);
        }) / copies, false);
    std::printf("%-8zu %-9zu %-26s %12.3f   (read + write) / tessellation, default layout\n", n,
                frame.contacts.size(), "ratio", (read_default + write_default) / tessellate);
  }
  return 0;
}
