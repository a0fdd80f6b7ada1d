// Benchmarks of the analyses, each beside its baseline in the same run (docs/performance.md):
// tessellation against the bare CGAL insertion of the same weighted points and against exact
// constructions, FFT correlation
// against the real-space sum, and persistence at 1000 frames x 8000 contacts.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <random>

#include "archive.hpp"

#include "correlation.hpp"
#include "persistence.hpp"
#include "simulation.hpp"
#include "tessellation.hpp"

namespace {

using namespace gs;

/// A dense sheared configuration of n grains: the last frame of $GS_BENCH_FRAMES/prep<n>.h5
/// (written by tests/bench/sim_bench.sh) when present, else gs-sim's random start at ν = 0.5.
const Frame& configuration(std::int64_t n) {
  static std::map<std::int64_t, Frame> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    const char* dir = std::getenv("GS_BENCH_FRAMES");
    const std::string path = std::string(dir ? dir : "") + "/prep" + std::to_string(n) + ".h5";
    if (dir && std::filesystem::exists(path)) {
      ArchiveReader reader(path);
      it = cache.emplace(n, reader.read_frame(reader.frame_count() - 1)).first;
    } else {
      SimParameters p;
      p.grains = n;
      p.initial_solid_fraction = 0.5;
      it = cache.emplace(n, sim::Simulation(p).frame()).first;
    }
  }
  return it->second;
}

void Tessellation(benchmark::State& state) {
  const Frame& f = configuration(state.range(0));
  analyze::RadicalTessellation t;
  for (auto _ : state) {
    t.compute(f);
    benchmark::DoNotOptimize(t.areas().data());
  }
  state.counters["images"] = double(t.image_count());
}

/// The same tessellation with exact constructions (Epeck), and how far the inexact areas are
/// from it (largest relative difference over the cells).
void ExactTessellation(benchmark::State& state) {
  const Frame& f = configuration(state.range(0));
  analyze::RadicalTessellation inexact;
  inexact.compute(f);
  std::vector<double> exact;
  for (auto _ : state) {
    exact = analyze::exact_power_areas(f);
    benchmark::DoNotOptimize(exact.data());
  }
  double worst = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k)
    if (exact[k] > 0) worst = std::max(worst, std::abs(inexact.areas()[k] - exact[k]) / exact[k]);
  state.counters["max_rel_diff"] = worst;
}

void BareCgalInsertion(benchmark::State& state) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const Frame& f = configuration(state.range(0));
  std::vector<K::Weighted_point_2> points;
  for (std::size_t k = 0; k < f.size(); ++k)
    points.emplace_back(K::Point_2(f.position[k].x, f.position[k].y), f.radius[k] * f.radius[k]);
  for (auto _ : state) {
    CGAL::Regular_triangulation_2<K> rt;
    rt.insert(points.begin(), points.end());
    benchmark::DoNotOptimize(rt.number_of_vertices());
  }
}

void Correlation(benchmark::State& state, analyze::SolidFractionCorrelation::Method method) {
  // A cheap analytic field isolates the estimator; CorrelationOfTessellation adds the lookups.
  const Frame& f = configuration(state.range(0));
  for (auto _ : state) {
    analyze::SolidFractionCorrelation c(0.25, 6.0, method);
    c.add(f, [](Vec2 r) { return std::sin(r.x) * std::cos(1.3 * r.y); });
    benchmark::DoNotOptimize(c.values().data());
  }
}

void CorrelationOfTessellation(benchmark::State& state) {
  const Frame& f = configuration(state.range(0));
  analyze::RadicalTessellation t;
  for (auto _ : state) {
    t.compute(f);
    analyze::SolidFractionCorrelation c(0.25, 6.0);
    c.add(f, [&](Vec2 r) { return t.solid_fractions()[t.locate(r)]; });
    benchmark::DoNotOptimize(c.values().data());
  }
}

void Persistence(benchmark::State& state) {
  const int frames = 1000, contacts = 8000, grains = 16000;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Frame base;
  base.box = Box(200.0, 80.0);
  for (int k = 0; k < grains; ++k) {
    base.position.push_back({0.0125 * k, 1.0});
    base.velocity.push_back({});
    base.angular_velocity.push_back(0.0);
    base.radius.push_back(0.5);
    base.mass.push_back(1.0);
    base.id.push_back(k);
  }
  std::vector<Frame> list;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> active;
  for (int t = 0; t < frames; ++t) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> next;
    for (const auto& c : active)
      if (u(rng) < 0.98) next.push_back(c);
    while (int(next.size()) < contacts) {
      const auto a = static_cast<std::uint32_t>(u(rng) * (grains - 2));
      next.emplace_back(a, a + 1);
    }
    active = next;
    Frame f = base;
    f.strain = 0.01 * t;
    for (const auto& [i, j] : active) f.contacts.push_back(i, j, 1.0, 0.0, 1e-3);
    list.push_back(std::move(f));
  }
  for (auto _ : state) {
    analyze::ContactPersistence p;
    for (const auto& f : list) p.add(f);
    p.compute();
    benchmark::DoNotOptimize(p.values().data());
  }
}

}  // namespace

BENCHMARK(Tessellation)->Arg(4000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK(ExactTessellation)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK(BareCgalInsertion)->Arg(4000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Correlation, fft, analyze::SolidFractionCorrelation::Method::fft)
    ->Arg(1000)->Arg(4000)->Arg(16000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Correlation, direct, analyze::SolidFractionCorrelation::Method::direct)
    ->Arg(1000)->Arg(4000)->Arg(16000)->Unit(benchmark::kMillisecond);
BENCHMARK(CorrelationOfTessellation)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK(Persistence)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
