#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "error.hpp"
#include "frame_observables.hpp"
#include "network.hpp"
#include "simulation.hpp"

using namespace gs;
using namespace gs::analyze;

namespace {

constexpr double pi = std::numbers::pi;

/// Isolated pairs of grains far apart, contact e along angle theta[e] with branch length
/// length[e] (overlap 0.001), normal force fn[e] and tangential force ft[e]: a network built by
/// hand, at rest.
Frame pairs_at(const std::vector<double>& theta, const std::vector<double>& length, const std::vector<double>& fn,
               const std::vector<double>& ft) {
  Frame f;
  const std::size_t m = theta.size();
  const double spacing = 4.0;
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(double(m))));
  f.box = Box(spacing * double(side) + 12.0, spacing * double(side) + 12.0, 0.0);
  for (std::size_t e = 0; e < m; ++e) {
    const Vec2 centre{2.0 + spacing * double(e % side), 2.0 + spacing * double(e / side)};
    const Vec2 n{std::cos(theta[e]), std::sin(theta[e])};
    const double r = 0.5 * (length[e] + 0.001);
    f.position.push_back(centre - 0.5 * length[e] * n);
    f.position.push_back(centre + 0.5 * length[e] * n);
    for (int k = 0; k < 2; ++k) {
      f.velocity.push_back({0.0, 0.0});
      f.angular_velocity.push_back(0.0);
      f.radius.push_back(r);
      f.mass.push_back(1.0);
      f.id.push_back(static_cast<std::int64_t>(f.id.size()));
    }
    f.contacts.push_back(static_cast<std::uint32_t>(2 * e), static_cast<std::uint32_t>(2 * e + 1), fn[e], ft[e], 0.001);
  }
  return f;
}

NetworkAnalysis::Options no_rdf() {
  NetworkAnalysis::Options o;
  o.rdf_max = 0.0;
  return o;
}

/// A network of M contacts at uniform angles with the Fourier forms of NetworkAnalysis:
/// f_n = 1 + a_n cos 2(θ − θ_n), f_t = −a_t sin 2(θ − θ_t), l = 1 + a_l cos 2(θ − θ_l).
Frame fourier_network(std::size_t m, double a_n, double theta_n, double a_t, double theta_t, double a_l, double theta_l) {
  std::vector<double> theta, length, fn, ft;
  for (std::size_t e = 0; e < m; ++e) {
    const double t = (double(e) + 0.5) * pi / double(m);
    theta.push_back(t);
    fn.push_back(1.0 + a_n * std::cos(2.0 * (t - theta_n)));
    ft.push_back(-a_t * std::sin(2.0 * (t - theta_t)));
    length.push_back(1.0 + a_l * std::cos(2.0 * (t - theta_l)));
  }
  return pairs_at(theta, length, fn, ft);
}

}  // namespace

// The parts of the contact stress add up to it, and kinetic + contact is the stress gs-sim
// stores for the same step (where the list carries every force: tests/test_import.cpp), in a
// cohesive sheared packing with attractive and repulsive contacts and pairs across the boundary.
TEST(Network, StressPartsAddUpToTheEnginesStress) {
  SimParameters p;
  p.grains = 300;
  p.cohesion_number = 2.0;
  sim::Simulation s(p);
  s.advance(30000);
  const NetworkAnalysis analysis(p.inertial_number, {p.friction, p.stiffness, false}, no_rdf());
  int compared = 0;
  for (int block = 0; block < 40; ++block) {
    s.advance(211);
    const Frame f = s.frame();
    const NetworkFrame n = analysis.measure(f);
    const Observables engine = s.observe(), recomputed = frame_observables(f, p.inertial_number);
    double scale = 0.0;
    for (double v : engine.stress) scale = std::max(scale, std::abs(v));
    ASSERT_GT(n.tensile_contacts, 0u);
    ASSERT_LT(n.tensile_contacts, n.contacts);
    for (int c = 0; c < 4; ++c) {
      const double by_force = n.normal_compressive[c] + n.normal_tensile[c] + n.tangential_compressive[c] +
                              n.tangential_tensile[c];
      EXPECT_NEAR(by_force, n.contact[c], 1e-13 * scale);
      EXPECT_NEAR(n.strong[c] + n.weak[c], n.contact[c], 1e-13 * scale);
      EXPECT_NEAR(n.kinetic[c] + n.contact[c], recomputed.stress[c], 1e-13 * scale);
    }
    // The engine's stress: equal wherever no contact opened in the step itself.
    if (std::abs(recomputed.stress[3] - engine.stress[3]) < 1e-9 * scale) {
      ++compared;
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(n.kinetic[c] + n.contact[c], engine.stress[c], 1e-10 * scale);
      EXPECT_NEAR(n.mu, -engine.stress[1] / engine.stress[3], 1e-9);
    }
  }
  EXPECT_GT(compared, 30);
}

// Contacts at prescribed angles: three along θ and one across it give F = diag(3/4, 1/4) in
// their frame, a_c = 2 (F_1 − F_2)/(F_1 + F_2) = 1 along θ.
TEST(Network, FabricOfContactsAtPrescribedAngles) {
  const NetworkAnalysis analysis(0.0, {}, no_rdf());
  for (double along : {0.0, pi / 4, 2 * pi / 3}) {
    const std::vector<double> theta{along, along, along, along + pi / 2};
    const NetworkFrame n = analysis.measure(pairs_at(theta, {1, 1, 1, 1}, {1, 1, 1, 1}, {0, 0, 0, 0}));
    EXPECT_NEAR(n.fabric.magnitude(), 1.0, 1e-12);
    EXPECT_NEAR(n.fabric.direction_deg(), std::fmod(along * 180 / pi, 180.0), 1e-9);
    // Forces and lengths alike along every direction: no anisotropy of their own.
    EXPECT_NEAR(n.normal.magnitude(), 0.0, 1e-12);
    EXPECT_NEAR(n.branch.magnitude(), 0.0, 1e-12);
    EXPECT_EQ(n.rattlers, 8u);  // every grain has one contact
  }
  // Uniform angles: isotropic.
  const NetworkFrame iso = analysis.measure(fourier_network(36, 0, 0, 0, 0, 0, 0));
  EXPECT_NEAR(iso.fabric.magnitude(), 0.0, 1e-12);
}

// A force set with known anisotropies at uniform angles (a_c = 0): the analysis gives back a_n,
// a_t, a_l and their directions exactly, and the angular averages are the Fourier forms.
TEST(Network, ForceAnisotropiesOfAKnownForceSet) {
  NetworkAnalysis::Options o = no_rdf();
  o.angle_bins = 36;
  NetworkAnalysis analysis(0.0, {}, o);
  const double a_n = 0.4, th_n = 2.3, a_t = 0.15, th_t = 2.1, a_l = 0.05, th_l = 0.4;
  const NetworkFrame n = analysis.measure(fourier_network(36, a_n, th_n, a_t, th_t, a_l, th_l));
  EXPECT_NEAR(n.fabric.magnitude(), 0.0, 1e-12);
  EXPECT_NEAR(n.normal.magnitude(), a_n, 1e-12);
  EXPECT_NEAR(n.normal.direction_deg(), th_n * 180 / pi, 1e-9);
  EXPECT_NEAR(n.tangential.magnitude(), a_t, 1e-12);
  EXPECT_NEAR(n.tangential.direction_deg(), th_t * 180 / pi, 1e-9);
  EXPECT_NEAR(n.branch.magnitude(), a_l, 1e-12);
  EXPECT_NEAR(n.branch.direction_deg(), th_l * 180 / pi, 1e-9);
  analysis.add(n);
  const auto s = analysis.summary();
  for (std::size_t b = 0; b < s.angle_deg.size(); ++b) {
    const double t = s.angle_deg[b] * pi / 180;
    EXPECT_NEAR(s.angle_density[b], 1.0 / pi, 1e-12);
    EXPECT_NEAR(s.angle_normal[b], 1.0 + a_n * std::cos(2 * (t - th_n)), 1e-12);
    EXPECT_NEAR(s.angle_tangential[b], -a_t * std::sin(2 * (t - th_t)), 1e-12);
    EXPECT_NEAR(s.angle_branch[b], 1.0 + a_l * std::cos(2 * (t - th_l)), 1e-12);
  }
}

// The stress–force–fabric relation is first order: with all four anisotropies at a along the
// same direction (the contact count, f_n, f_t and l all following their Fourier forms), its
// estimate 2a of μ* misses the measured one by a relative O(a²).
TEST(Network, StressForceFabricRelationHoldsToFirstOrder) {
  const NetworkAnalysis analysis(0.0, {}, no_rdf());
  const double dir = 3 * pi / 4;  // the compression axis of simple shear
  std::vector<double> errors;
  for (double a : {0.1, 0.05, 0.025}) {
    // a_c through the angles' density: M contacts at θ_k spaced by 1/P(θ).
    std::vector<double> theta, length, fn, ft;
    const std::size_t m = 2000;
    for (std::size_t e = 0; e < m; ++e) {
      // Inverse of the cumulative of P(θ) ∝ 1 + a cos 2(θ − dir), by Newton steps.
      const double target = (double(e) + 0.5) / double(m) * pi;
      double t = target;
      for (int k = 0; k < 50; ++k)
        t -= (t + 0.5 * a * (std::sin(2 * (t - dir)) - std::sin(-2 * dir)) - target) / (1 + a * std::cos(2 * (t - dir)));
      theta.push_back(t);
      fn.push_back(1.0 + a * std::cos(2 * (t - dir)));
      ft.push_back(-a * std::sin(2 * (t - dir)));
      length.push_back(1.0 + a * std::cos(2 * (t - dir)));
    }
    const NetworkFrame n = analysis.measure(pairs_at(theta, length, fn, ft));
    EXPECT_NEAR(n.fabric.magnitude(), a, 0.02 * a);
    EXPECT_NEAR(n.fabric.direction_deg(), 135.0, 0.1);
    EXPECT_NEAR(n.mu_sff_aligned, 2 * a, 0.15 * a);
    EXPECT_GT(n.mu, 0.0);
    errors.push_back(std::abs(n.mu_sff - n.mu));
  }
  // Products of two anisotropies (frequencies 0 and 4) change only the pressure, so the
  // relative error is O(a²) and the error of μ* ≈ 2a is O(a³): 8 times smaller at half the a.
  EXPECT_LT(errors[0], 0.1 * 0.1 * 0.2);
  for (std::size_t k = 1; k < errors.size(); ++k) {
    EXPECT_GT(errors[k - 1] / errors[k], 7.0);
    EXPECT_LT(errors[k - 1] / errors[k], 9.0);
  }
}

// Rattlers are the grains with fewer than two contacts; z* counts the contacts between the
// others: a triangle A B C with D hanging on A and E alone has rattlers D and E, z* = 2.
TEST(Network, RattlersAndTheCoordinationOfTheRest) {
  Frame f;
  f.box = Box(20.0, 20.0, 0.0);
  f.position = {{5, 5}, {6, 5}, {5.5, 5 + std::sqrt(0.75)}, {4, 5}, {15, 15}};
  for (std::size_t k = 0; k < 5; ++k) {
    f.velocity.push_back({0, 0});
    f.angular_velocity.push_back(0);
    f.radius.push_back(0.5005);
    f.mass.push_back(1);
    f.id.push_back(static_cast<std::int64_t>(k));
  }
  f.contacts.push_back(0, 1, 1, 0, 0.001);
  f.contacts.push_back(1, 2, 1, 0, 0.001);
  f.contacts.push_back(0, 2, 1, 0, 0.001);
  f.contacts.push_back(0, 3, 1, 0, 0.001);
  const NetworkFrame n = NetworkAnalysis(0.0, {}, no_rdf()).measure(f);
  EXPECT_EQ(n.rattlers, 2u);
  EXPECT_DOUBLE_EQ(n.coordination, 2.0 * 4 / 5);
  EXPECT_DOUBLE_EQ(n.coordination_without_rattlers, 2.0);
}

// Mobilisation |f_t| / (μ f_limit): the elastic limit μ k_n h, or μ max(f_n, 0).
TEST(Network, MobilisationAgainstTheLawsLimit) {
  const std::vector<double> theta{0, 1, 2, 3};
  // μ k_n h = 0.5 × 100 × 0.001 = 0.05.
  const Frame f = pairs_at(theta, {1, 1, 1, 1}, {0.2, 0.2, -0.1, 0.0}, {0.05, -0.025, 0.05, 0.0});
  NetworkAnalysis::Options o = no_rdf();
  o.mobilisation_bins = 4;
  NetworkAnalysis elastic(0.0, {0.5, 100.0, false}, o), total(0.0, {0.5, NAN, true}, o);
  const NetworkFrame e = elastic.measure(f), t = total.measure(f);
  EXPECT_EQ(e.frictioned, 4u);
  EXPECT_EQ(e.sliding, 2u);  // |f_t| = 0.05 at the limit, whatever f_n
  EXPECT_EQ(e.unfrictioned, 0u);
  EXPECT_EQ(e.mobilisation_histogram, (std::vector<double>{1, 0, 1, 2}));  // 0, 0.5, 1, 1
  // Total limit μ max(f_n, 0) = 0.1 for the first two; the pulled and the unloaded contacts have none.
  EXPECT_EQ(t.frictioned, 2u);
  EXPECT_EQ(t.unfrictioned, 2u);
  EXPECT_EQ(t.sliding, 0u);
  EXPECT_EQ(t.mobilisation_histogram, (std::vector<double>{0, 1, 1, 0}));  // 0.5, 0.25
  EXPECT_FALSE(FrictionLimit{}.known());
  EXPECT_EQ(NetworkAnalysis(0.0, {}, o).measure(f).mobilisation_histogram.size(), 0u);
}

// g(r) counts every pair within r_max by its minimum image under the Lees–Edwards shift: the
// same counts as a brute-force search over every pair and lattice image, and 1 for an ideal gas.
TEST(Network, PairCorrelationIsExactUnderTheShiftAndOneForAGas) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Frame f;
  f.box = Box(60.0, 50.0, 21.7);  // a sheared cell
  const std::size_t n = 3000;
  for (std::size_t k = 0; k < n; ++k) {
    f.position.push_back({60.0 * u(random), 50.0 * u(random)});
    f.velocity.push_back({0, 0});
    f.angular_velocity.push_back(0);
    f.radius.push_back(0.5);
    f.mass.push_back(1);
    f.id.push_back(static_cast<std::int64_t>(k));
  }
  f.contacts.push_back(0, 1, 1.0, 0.0, 0.001);  // a network is required; its content does not matter here
  NetworkAnalysis::Options o;
  o.rdf_bin = 0.25;
  o.rdf_max = 5.0;
  NetworkAnalysis analysis(0.0, {}, o);
  const NetworkFrame nf = analysis.measure(f);
  std::vector<double> brute(nf.pair_counts.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      double best = INFINITY;
      f.box.for_each_image(2, 3, [&](ImageShift t) {
        best = std::min(best, norm2(f.position[j] + f.box.lattice_vector(t) - f.position[i]));
      });
      const double r = std::sqrt(best);
      if (r < o.rdf_max) brute[static_cast<std::size_t>(r / o.rdf_bin)] += 1.0;
    }
  EXPECT_EQ(nf.pair_counts, brute);
  analysis.add(nf);
  const auto s = analysis.summary();
  double mean = 0.0;
  for (double g : s.rdf_g) mean += g / double(s.rdf_g.size());
  EXPECT_NEAR(mean, 1.0, 0.01);
}

TEST(Network, RefusesWhatItCannotMeasure) {
  Frame empty = pairs_at({0.0}, {1.0}, {1.0}, {0.0});
  empty.contacts.clear();
  const NetworkAnalysis analysis(0.0, {}, no_rdf());
  EXPECT_THROW(analysis.measure(empty), InputError);
  NetworkAnalysis::Options o;
  o.rdf_max = 50.0;  // beyond half of this small cell
  EXPECT_THROW(NetworkAnalysis(0.0, {}, o).measure(pairs_at({0.0}, {1.0}, {1.0}, {0.0})), InputError);
  for (auto change : std::vector<void (*)(NetworkAnalysis::Options&)>{
           [](NetworkAnalysis::Options& x) { x.force_bin = 0.0; },
           [](NetworkAnalysis::Options& x) { x.force_bin = 1e-9; },
           [](NetworkAnalysis::Options& x) { x.rdf_bin = -1.0; },
           [](NetworkAnalysis::Options& x) { x.rdf_max = NAN; },
           [](NetworkAnalysis::Options& x) { x.angle_bins = 1; },
           [](NetworkAnalysis::Options& x) { x.mobilisation_bins = 0; }}) {
    NetworkAnalysis::Options bad;
    change(bad);
    EXPECT_THROW(NetworkAnalysis(0.0, {}, bad), UsageError);
  }
  EXPECT_THROW(NetworkAnalysis(NAN, {}, NetworkAnalysis::Options{}), UsageError);
  EXPECT_THROW(NetworkAnalysis(0.0, {}, no_rdf()).summary(), InputError);
}
