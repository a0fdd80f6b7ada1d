// The pressure control's loop, measured: the data behind docs/model.md ("Pressure control") and
// docs/accuracy.md. For each scene, the same start is run twice, with the explicit update
// dH/dt = (σ_yy − P) L/g_P on last step's σ_yy and with the default update that takes in the
// dashpots' response to the cell's own rate. Per time step over the second half of the run it
// samples σ_yy, Ḣ and the loop gain λ = G L/(g_P H), G = −∂σ_yy/∂(Ḣ/H); it prints their means,
// σ_yy's block error and spread, the lag-1 correlation of Ḣ from step to step (−1: the height
// flips every step) and the spread of G Ḣ/H, the part of σ_yy that the cell's rate itself sets.
//
// Usage: pressure_loop [GRAINS [STRAIN [SCENE...]]]   (defaults 1000, 12, every scene: the run of
// data/accuracy/pressure_loop.txt, docs/accuracy.md; at strain 6 the dilute start is still compacting)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "simulation.hpp"
#include "statistics.hpp"

using namespace gs;
using namespace gs::sim;

namespace {

struct Scene {
  const char* name;
  double eta, friction, restitution, time_step, damping;
  const char* coulomb;
  bool pull;
  double stiffness = 1e4, aspect = 1.0, inertial = 0.1;
};

struct Sampled {
  double gain = 0, sigma = 0, sigma_error = 0, sigma_spread = 0, lag1 = 0, rate_part = 0;
  double low = 0, high = 0;
  bool diverged = false;
};

double spread(const std::vector<double>& x) {
  double m = 0, v = 0;
  for (double a : x) m += a;
  m /= static_cast<double>(x.size());
  for (double a : x) v += (a - m) * (a - m);
  return std::sqrt(v / static_cast<double>(x.size()));
}

Sampled run(const Scene& scene, std::int64_t grains, double strain, bool explicit_update) {
  SimParameters p;
  p.grains = grains;
  p.inertial_number = scene.inertial;
  p.cohesion_number = scene.eta;
  p.friction = scene.friction;
  p.restitution = scene.restitution;
  p.time_step = scene.time_step;
  p.pressure_damping = scene.damping;
  p.coulomb_limit = scene.coulomb;
  p.dashpot_pull = scene.pull;
  p.stiffness = scene.stiffness;
  p.aspect_ratio = scene.aspect;
  p.strain = strain;
  p.seed = 1;
  Simulation s(p);
  if (explicit_update) s.use_explicit_pressure_update();
  const std::int64_t steps = static_cast<std::int64_t>(strain / (s.scales().shear_rate * s.scales().dt));
  std::vector<double> sigma, rate, gain, rate_part;
  Sampled out;
  try {
    for (std::int64_t k = 0; k < steps; ++k) {
      s.step();
      if (2 * k < steps) continue;
      sigma.push_back(s.stress()[3]);
      rate.push_back(s.height_rate());
      const double lambda = s.pressure_loop_gain();
      gain.push_back(lambda);
      // G Ḣ/H = λ g_P Ḣ / L.
      rate_part.push_back(lambda * p.pressure_damping * s.height_rate() / s.box().length());
    }
  } catch (const Divergence&) {
    out.diverged = true;
  }
  if (sigma.size() < 16) {
    out.diverged = true;
    return out;
  }
  for (double g : gain) out.gain += g / static_cast<double>(gain.size());
  const analyze::Estimate e = analyze::block_average(sigma);
  out.sigma = e.mean;
  out.sigma_error = e.error;
  out.sigma_spread = spread(sigma);
  out.low = out.high = sigma[0];
  for (double x : sigma) {
    out.low = std::min(out.low, x);
    out.high = std::max(out.high, x);
  }
  double m = 0;
  for (double r : rate) m += r / static_cast<double>(rate.size());
  double c0 = 0, c1 = 0;
  for (std::size_t k = 0; k < rate.size(); ++k) {
    c0 += (rate[k] - m) * (rate[k] - m);
    if (k + 1 < rate.size()) c1 += (rate[k] - m) * (rate[k + 1] - m);
  }
  out.lag1 = c0 > 0 ? c1 / c0 : 0.0;
  out.rate_part = spread(rate_part);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t grains = argc > 1 ? std::atoll(argv[1]) : 1000;
  const double strain = argc > 2 ? std::atof(argv[2]) : 12.0;
  const std::vector<Scene> scenes = {
      {"eta0", 0, 0.4, 0.1, 0.02, 50, "elastic", true},
      {"eta0_gP5", 0, 0.4, 0.1, 0.02, 5, "elastic", true},
      {"eta0_gP10", 0, 0.4, 0.1, 0.02, 10, "elastic", true},
      {"eta0_gP20", 0, 0.4, 0.1, 0.02, 20, "elastic", true},
      {"eta10", 10, 0.4, 0.1, 0.02, 50, "elastic", true},
      {"eta10_total", 10, 0.4, 0.1, 0.02, 50, "total", true},
      {"eta10_total_nopull", 10, 0.4, 0.1, 0.02, 50, "total", false},
      {"eta10_mu0", 10, 0.0, 0.1, 0.02, 50, "elastic", true},
      {"eta10_mu0_dt0.005", 10, 0.0, 0.1, 0.005, 50, "elastic", true},
      {"eta10_mu0_e0.3", 10, 0.0, 0.3, 0.02, 50, "elastic", true},
      {"eta10_mu0_gP500", 10, 0.0, 0.1, 0.02, 500, "elastic", true},
      {"eta2_mu0", 2, 0.0, 0.1, 0.02, 50, "elastic", true},
      {"eta5_mu0", 5, 0.0, 0.1, 0.02, 50, "elastic", true},
      {"eta2_k1e5", 2, 0.4, 0.1, 0.02, 50, "elastic", true, 1e5},
      {"eta10_mu0_aspect4", 10, 0.0, 0.1, 0.02, 50, "elastic", true, 1e4, 4.0},
      {"eta30_total", 30, 0.4, 0.1, 0.02, 50, "total", true},
      {"eta30", 30, 0.4, 0.1, 0.02, 50, "elastic", true},
      {"eta100", 100, 0.4, 0.1, 0.02, 50, "elastic", true},
      {"eta20_I0.025", 20, 0.4, 0.1, 0.02, 50, "elastic", true, 1e4, 1.0, 0.025},
      {"eta100_I0.025", 100, 0.4, 0.1, 0.02, 50, "elastic", true, 1e4, 1.0, 0.025},
  };
  std::vector<std::string> wanted(argv + std::min(argc, 3), argv + argc);
  std::printf("# N = %lld, I = 0.1 unless the scene says, strain %g, samples every step over the second half\n",
              static_cast<long long>(grains), strain);
  std::printf("# scene update lambda sigma_yy error spread min max lag1(dH/dt) spread(G dH/dt/H)\n");
  for (const Scene& scene : scenes) {
    bool take = wanted.empty();
    for (const auto& w : wanted) take = take || w == scene.name;
    if (!take) continue;
    for (bool explicit_update : {true, false}) {
      const Sampled r = run(scene, grains, strain, explicit_update);
      if (r.diverged) {
        std::printf("%s %s diverged\n", scene.name, explicit_update ? "explicit" : "default");
      } else {
        std::printf("%s %s %.3f %.4f %.4f %.3f %.2f %.2f %.3f %.3f\n", scene.name,
                    explicit_update ? "explicit" : "default", r.gain, r.sigma, r.sigma_error,
                    r.sigma_spread, r.low, r.high, r.lag1, r.rate_part);
      }
      std::fflush(stdout);
    }
  }
}
