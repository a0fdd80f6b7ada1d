// The network analysis against the archive read of the same frames (docs/performance.md,
// "Analyses"): for each ARCHIVE, the time per frame of reading its last FRAMES frames, of
// NetworkAnalysis::measure on them without g(r), with g(r) on every frame (r_max = 5 d), and
// as the command runs by default (g(r) on every 10th frame), with their ratios to the read,
// best of 3 rounds. Prints one row per archive.
//
//   bench_network [FRAMES] ARCHIVE...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "archive.hpp"
#include "best_of.hpp"
#include "network.hpp"
#include "rheology.hpp"
#include "run.hpp"

namespace {

using namespace gs;

using bench::best_of;

}  // namespace

int main(int argc, char** argv) {
  int first = 1;
  std::size_t frames = 50;
  if (argc > 1 && std::string(argv[1]).find_first_not_of("0123456789") == std::string::npos) {
    frames = static_cast<std::size_t>(std::atol(argv[1]));
    first = 2;
  }
  std::printf("# archive grains contacts/frame frames read_ms/frame | network ms/frame and ratio to the read: "
              "no g(r); g(r) every frame; the default (g(r) every 10th frame)\n");
  for (int a = first; a < argc; ++a) {
    ArchiveReader reader(argv[a]);
    const std::size_t count = reader.frame_count(), from = count > frames ? count - frames : 0;
    std::vector<Frame> read;
    const double read_s = best_of(3, [&] {
      read.clear();
      for (std::size_t k = from; k < count; ++k) read.push_back(reader.read_frame(k));
    });
    const double rate = shear_rate_of(reader.parameters());
    const analyze::FrictionLimit limit{numeric_parameter(reader.parameters(), key_of(&SimParameters::friction), NAN),
                                       numeric_parameter(reader.parameters(), key_of(&SimParameters::stiffness), NAN), false};
    analyze::NetworkAnalysis::Options bare, with_rdf;
    bare.rdf_max = 0.0;
    double contacts = 0.0;
    for (const Frame& f : read) contacts += double(f.contacts.size());
    auto time = [&](const analyze::NetworkAnalysis::Options& o, std::size_t every) {
      const analyze::NetworkAnalysis analysis(rate, limit, o);
      return best_of(3, [&] {
        for (std::size_t k = 0; k < read.size(); ++k) (void)analysis.measure(read[k], k % every == 0);
      });
    };
    const double bare_s = time(bare, 1), rdf_s = time(with_rdf, 1), default_s = time(with_rdf, with_rdf.rdf_every);
    const double n = double(read.size());
    std::printf("%s %zu %.0f %zu %.3f | %.3f %.2f | %.3f %.2f | %.3f %.2f\n", argv[a],
                read.empty() ? 0 : read[0].size(), contacts / n, read.size(), 1e3 * read_s / n, 1e3 * bare_s / n,
                bare_s / read_s, 1e3 * rdf_s / n, rdf_s / read_s, 1e3 * default_s / n, default_s / read_s);
  }
}
