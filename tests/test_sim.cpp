#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <omp.h>

#include <random>
#include <set>

#include "error.hpp"
#include "fixtures.hpp"
#include "shares.hpp"
#include "simulation.hpp"
#include "stream.hpp"

using namespace gs;
using namespace gs::sim;

namespace {

SimParameters quiet_parameters() {
  SimParameters p;
  p.inertial_number = 1e-12;  // no shear: the Lees–Edwards offset stays 0
  return p;
}

/// Two grains of diameter 1 approaching head on along x with relative speed `speed`.
Frame pair_frame(double gap, double speed) {
  Frame f;
  f.box = Box(20.0, 20.0, 0.0);
  f.position = {{9.5 - 0.5 * gap, 10.0}, {10.5 + 0.5 * gap, 10.0}};
  f.velocity = {{0.5 * speed, 0.0}, {-0.5 * speed, 0.0}};
  f.angular_velocity = {0.0, 0.0};
  f.radius = {0.5, 0.5};
  f.mass = {1.0, 1.0};
  f.id = {0, 1};
  return f;
}

double translational_energy(const Simulation& s) {
  double e = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) e += 0.5 * s.masses()[k] * norm2(s.velocities()[k]);
  return e;
}

double elastic_energy(const Simulation& s) {
  double e = 0.0;
  const auto c = s.frame().contacts;
  for (std::size_t k = 0; k < c.size(); ++k)
    e += 0.5 * s.parameters().stiffness * c.overlap[k] * c.overlap[k];
  return e;
}

}  // namespace

TEST(ContactScales, DampingMatchesThePapersValueForTheMeanPair) {
  SimParameters p;
  const auto c = contact_scales(p, 0.5);  // mean pair: m_ij = m / 2
  // ζ = −ln 0.1 / sqrt(π² + ln² 0.1) = 0.59116; g_n = 2 ζ sqrt(m_ij k_n) = 83.6 for the mean
  // pair, the paper's "g_n = 10², corresponding to e = 0.1" to its one significant figure.
  const double g = 2.0 * c.damping_ratio * std::sqrt(0.5 * p.stiffness);
  EXPECT_NEAR(c.damping_ratio, 0.59116, 1e-5);
  EXPECT_NEAR(g, 83.60, 0.01);
}

TEST(Simulation, BinaryCollisionRestitutionIsPointOne) {
  auto p = quiet_parameters();
  p.friction = 0.0;
  for (double speed : {0.05, 1.0}) {
    Simulation s(p, pair_frame(0.01, speed));
    s.fix_height();
    for (int k = 0; k < 200000; ++k) {
      s.step();
      if (s.positions()[1].x - s.positions()[0].x > 1.02) break;
    }
    const double after = s.velocities()[1].x - s.velocities()[0].x;
    EXPECT_NEAR(after / speed, 0.1, 0.001) << "speed " << speed;
  }
}

TEST(Simulation, UnequalPairsAlsoRestituteAtPointOne) {
  auto p = quiet_parameters();
  p.friction = 0.0;
  auto f = pair_frame(0.01, 0.5);
  f.radius = {0.4, 0.6};
  f.mass = {0.64, 1.44};
  f.position = {{9.6, 10.0}, {10.61, 10.0}};
  Simulation s(p, f);
  s.fix_height();
  const double before = s.velocities()[0].x - s.velocities()[1].x;
  for (int k = 0; k < 200000 && s.positions()[1].x - s.positions()[0].x < 1.02; ++k) s.step();
  EXPECT_NEAR((s.velocities()[1].x - s.velocities()[0].x) / before, 0.1, 0.001);
}

TEST(Simulation, UndampedFrictionlessEnergyErrorIsSecondOrder) {
  auto p = quiet_parameters();
  p.restitution = 1.0;
  p.friction = 0.0;
  p.stiffness_ratio = 0.0;
  Frame start = test::deposit(60, Box(12.0, 12.0, 0.0), 0.5, 4);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  for (auto& v : start.velocity) v = {g(rng), g(rng)};
  double errors[2];
  int index = 0;
  for (double fraction : {0.04, 0.02}) {
    p.time_step = fraction;
    Simulation s(p, start);
    s.fix_height();
    const double e0 = translational_energy(s) + elastic_energy(s);
    double worst = 0.0;
    const double duration = 3.0;
    const auto steps = static_cast<int>(duration / s.scales().dt);
    for (int k = 0; k < steps; ++k) {
      s.step();
      worst = std::max(worst, std::abs(translational_energy(s) + elastic_energy(s) - e0) / e0);
    }
    errors[index++] = worst;
  }
  EXPECT_LT(errors[0], 0.05);
  // Halving dt divides a second-order error by about 4.
  EXPECT_GT(errors[0] / errors[1], 2.8) << errors[0] << " " << errors[1];
  EXPECT_LT(errors[0] / errors[1], 6.0) << errors[0] << " " << errors[1];
}

TEST(Simulation, ForcesObeyNewtonsThirdLaw) {
  SimParameters p;
  p.grains = 300;
  p.cohesion_number = 1.0;
  Simulation s(p);
  for (int k = 0; k < 30000; ++k) s.step();  // compacted and sheared: many contacts
  ASSERT_GT(s.frame().contacts.size(), 200u);
  Vec2 total{};
  double scale = 0.0;
  for (const Vec2& f : s.forces()) {
    total += f;
    scale += norm(f);
  }
  EXPECT_LT(norm(total), 1e-12 * scale);
}

TEST(Simulation, CellListMatchesBruteForceInAShearedCell) {
  for (double delta : {0.0, 3.1, -7.49, 7.4999}) {
    for (double height : {15.0, 22.0}) {
      auto p = quiet_parameters();
      p.inertial_number = 0.1;
      Simulation s(p, test::deposit(250, Box(15.0, height, delta), 0.45, 7));
      EXPECT_EQ(s.neighbour_pairs(), s.brute_force_pairs()) << "delta " << delta << " H " << height;
    }
  }
}

TEST(Simulation, VerletListKeepsEveryContactWhileShearing) {
  SimParameters p;
  p.grains = 400;
  Simulation s(p);
  for (int k = 0; k < 20000; ++k) {
    s.step();
    if (k % 50 != 0) continue;
    // Every pair closer than contact must be in the list, whatever δ and H are now (the list
    // is rebuilt by displacements apart from the mean flow, so a pair may drift far in the
    // laboratory frame between rebuilds).
    const auto listed = s.neighbour_pairs();
    const std::set<std::pair<std::uint32_t, std::uint32_t>> in_list(listed.begin(), listed.end());
    const auto position = s.positions();
    const auto radius = s.radii();
    // ... and among the contacts of the last force evaluation: the pair loop skips listed
    // pairs whose last measured gap the clock of possible approach has not yet used up, and
    // must never skip a touching one (the clock's displacement term at 0.1x fails here).
    const Frame f = s.frame();
    std::set<std::pair<std::uint32_t, std::uint32_t>> evaluated;
    for (std::size_t c = 0; c < f.contacts.size(); ++c) evaluated.insert({f.contacts.i[c], f.contacts.j[c]});
    std::size_t touching = 0;
    for (std::uint32_t i = 0; i < s.size(); ++i)
      for (std::uint32_t j = i + 1; j < s.size(); ++j) {
        if (norm(s.box().minimum_image(position[j] - position[i])) < radius[i] + radius[j]) {
          ASSERT_TRUE(in_list.count({i, j})) << i << " " << j << " at step " << k;
          ASSERT_TRUE(evaluated.count({i, j})) << i << " " << j << " not evaluated at step " << k;
          ++touching;
        }
      }
    EXPECT_EQ(touching, evaluated.size()) << "at step " << k;
  }
  EXPECT_GT(s.rebuild_count(), 2u);
}

TEST(Simulation, ContactFreeGasStaysOnTheAffineProfileAcrossTheBoundary) {
  // Rows 1.5 apart with a common vertical drift never touch. Without drift every grain stays
  // exactly on v_x = γ̇ (y − H/2) while δ winds round the cell; with drift u the velocity
  // relative to the profile, δv_x = −γ̇ u t, is continuous through every Lees–Edwards
  // crossing (the jump −γ̇H compensates the profile's jump exactly).
  const double rate = 0.2;
  for (double drift : {0.0, 0.7}) {
    SimParameters p;
    p.inertial_number = rate;
    Frame f;
    f.box = Box(30.0, 30.0, 0.0);
    for (int k = 0; k < 20; ++k) {
      const double y = 0.75 + 1.5 * k;
      f.position.push_back({1.3 * k, y});
      f.velocity.push_back({rate * (y - 15.0), drift});
      f.angular_velocity.push_back(0.0);
      f.radius.push_back(0.5);
      f.mass.push_back(1.0);
      f.id.push_back(k);
    }
    Simulation s(p, f);
    s.fix_height();
    const auto steps = static_cast<int>(50.0 / s.scales().dt);  // δ winds round 10 times
    int crossings = 0;
    double last_y = s.positions()[0].y;
    for (int k = 0; k < steps; ++k) {
      s.step();
      if (s.positions()[0].y < last_y - 1.0) ++crossings;
      last_y = s.positions()[0].y;
    }
    EXPECT_EQ(s.frame().contacts.size(), 0u);
    if (drift > 0) {
      EXPECT_GE(crossings, 1);
    }
    const auto position = s.positions();
    const auto velocity = s.velocities();
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double relative = velocity[k].x - rate * (position[k].y - 15.0);
      EXPECT_NEAR(relative, -rate * drift * s.time(), 1e-9) << "grain " << k << " drift " << drift;
      EXPECT_DOUBLE_EQ(velocity[k].y, drift);
    }
  }
}

TEST(Simulation, CohesivePairSettlesAtTheEquilibriumOverlap) {
  auto p = quiet_parameters();
  p.cohesion_number = 1.0;
  Simulation s(p, pair_frame(-0.001, 0.0));  // slightly overlapping, at rest
  s.fix_height();
  for (int k = 0; k < 40000; ++k) s.step();
  const double gamma = std::sqrt(2.0 * p.stiffness * p.cohesion_number);
  const double traction = gamma * gamma * 1.0 / (2.0 * p.stiffness);  // F_c, d_ij = 1
  const auto c = s.frame().contacts;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c.overlap[0], 4.0 * traction / p.stiffness, 1e-6 * 4.0 * traction / p.stiffness);
  EXPECT_NEAR(c.normal_force[0], 0.0, 1e-9);
}

TEST(Simulation, RejectsATimeStepAboveTheStabilityBound) {
  SimParameters p;
  p.grains = 100;
  p.time_step = 0.7;
  EXPECT_THROW(Simulation{p}, UsageError);
}

// A thread on a core that gets through its blocks at half the speed of the other's ends with
// the share that makes both finish at once; busy times within 10 % move nothing; every thread
// keeps a block however slow it is.
TEST(Shares, FollowTheThreadsSpeedsSoThatTheyFinishTogether) {
  // 8 blocks, 4 each; thread 0 took twice as long: 1 block per unit against 2.
  std::vector<std::size_t> bound{0, 4, 8};
  balance_shares(bound, {4.0, 2.0});
  ASSERT_EQ(bound.front(), 0u);
  ASSERT_EQ(bound.back(), 8u);
  // Predicted times at the measured speeds: thread 0 (bound[1] blocks at 1 per unit) and
  // thread 1 (8 - bound[1] at 2 per unit) differ by less than one block of either.
  const double t0 = bound[1] / 1.0, t1 = (8.0 - bound[1]) / 2.0;
  EXPECT_LE(std::abs(t0 - t1), 1.0);
  EXPECT_EQ(bound[1], 3u);  // 8 x 1/3, rounded
  // 125 blocks (N = 16000) on three cores of speeds 1 : 0.72 : 1, all shares equal at first.
  std::vector<std::size_t> three{0, 42, 84, 125};
  balance_shares(three, {42.0, 42.0 / 0.72, 41.0});
  const double speed[3] = {1.0, 0.72, 1.0};
  double slowest = 0.0, fastest = 1e300;
  for (int u = 0; u < 3; ++u) {
    const double time = (three[u + 1] - three[u]) / speed[u];
    slowest = std::max(slowest, time);
    fastest = std::min(fastest, time);
  }
  EXPECT_LT(slowest - fastest, 2.0 / 0.72);  // within a block of the slow core, either side
  // Within 10 %: unchanged.
  std::vector<std::size_t> close{0, 4, 8};
  balance_shares(close, {1.05, 1.0});
  EXPECT_EQ(close[1], 4u);
  // A thread a thousand times slower still keeps one block.
  std::vector<std::size_t> lopsided{0, 4, 8};
  balance_shares(lopsided, {4000.0, 4.0});
  EXPECT_EQ(lopsided[1], 1u);
}

TEST(Simulation, ResultsDoNotDependOnTheThreadCount) {
  SimParameters p;
  p.grains = 300;
  std::vector<Frame> frames;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation s(p);
    for (int k = 0; k < 3000; ++k) s.step();
    frames.push_back(s.frame());
  }
  EXPECT_EQ(frames[0], frames[1]);
}

TEST(Simulation, BatchesOfStepsDoNotChangeTheResults) {
  // A run advances in batches between its outputs; inside a batch the per-grain pass that
  // closes a step also opens the next, and the pressure control reads the stress parts it
  // has at hand then. Batched or stepped one at a time, on one thread or two, a sheared
  // cohesive run must give the same bits.
  // Start: a loose square lattice (ν ≈ 0.7) stirred at random, which touches within a few
  // hundred steps.
  Frame start;
  const int columns = 20, rows = 15;
  start.box = Box(columns, rows, 0.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < columns; ++x) {
      const double r = 0.45 + 0.05 * u(rng);
      start.position.push_back({x + 0.5, y + 0.5});
      start.radius.push_back(r);
      start.mass.push_back(r * r / 0.2533);
      start.velocity.push_back({0.1 * (y + 0.5 - 0.5 * rows) + 0.4 * (u(rng) - 0.5), 0.4 * (u(rng) - 0.5)});
      start.angular_velocity.push_back(0.0);
      start.id.push_back(static_cast<std::int64_t>(start.id.size()));
    }
  SimParameters p;
  p.cohesion_number = 1.0;
  std::vector<Frame> frames;
  std::vector<Observables> observed;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation one(p, start), batched(p, start);
    for (int k = 0; k < 1500; ++k) one.step();
    batched.advance(700);
    batched.advance(1);
    batched.advance(799);
    frames.push_back(one.frame());
    frames.push_back(batched.frame());
    observed.push_back(one.observe());
    observed.push_back(batched.observe());
  }
  for (std::size_t k = 1; k < frames.size(); ++k) {
    EXPECT_EQ(frames[0], frames[k]) << "run " << k;
    EXPECT_EQ(observed[0], observed[k]) << "run " << k;
  }
  EXPECT_GT(frames[0].contacts.size(), 100u);  // a touching packing, not a gas
  EXPECT_NE(frames[0].box.height(), start.box.height());  // the pressure control acted
}

TEST(Simulation, ACollapsingCellStopsEveryThreadAtTheSameStep) {
  // Grains at rest on a lattice three diameters apart in y (σ_yy = 0) under a pressure control
  // far too fast: each step takes 0.55 of the first height off the cell, so the second step of
  // a batch would make it negative (the rows, then 1.35 apart, never touch). The first step
  // opens the batch alone; the second cell is computed where one step closes and the next
  // opens, and every thread must leave there, none left waiting at a barrier.
  Frame start;
  const int columns = 12, rows = 12;  // two blocks of the force loop, so two threads run
  start.box = Box(1.5 * columns, 3.0 * rows, 0.0);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < columns; ++x) {
      start.position.push_back({1.5 * (x + 0.5), 3.0 * (y + 0.5)});
      start.radius.push_back(0.5);
      start.mass.push_back(1.0);
      start.velocity.push_back({0.0, 0.0});
      start.angular_velocity.push_back(0.0);
      start.id.push_back(static_cast<std::int64_t>(start.id.size()));
    }
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    SimParameters p;
    const double dt = Simulation(p, start).scales().dt;
    p.pressure_damping = dt * start.box.length() / (0.55 * start.box.height());
    Simulation collapsing(p, start);
    try {
      collapsing.advance(100);
      ADD_FAILURE() << "no divergence on " << threads << " threads";
    } catch (const Divergence& e) {
      EXPECT_NE(std::string(e.what()).find("cell height became"), std::string::npos) << e.what();
      EXPECT_EQ(e.step, 1) << e.what();
      EXPECT_EQ(collapsing.step_count(), 1);  // the first step was completed
    }
    EXPECT_NEAR(collapsing.box().height(), 0.45 * start.box.height(), 1e-9 * start.box.height());
  }
}

TEST(Simulation, CheckpointResumesBitForBit) {
  SimParameters p;
  p.grains = 200;
  p.cohesion_number = 0.5;
  Simulation a(p);
  for (int k = 0; k < 2000; ++k) a.step();
  const std::string path = ::testing::TempDir() + "/gs-test.checkpoint";
  a.save_checkpoint(path, {42});
  std::vector<std::int64_t> extra;
  Simulation b = Simulation::load_checkpoint(path, extra);
  EXPECT_EQ(extra, std::vector<std::int64_t>{42});
  for (int k = 0; k < 3000; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.frame(), b.frame());
  EXPECT_EQ(a.observe(), b.observe());
}

// The corpus's checkpoints (tests/fuzz/corpus/checkpoint, the content after the magic, written by
// an earlier build), loaded and saved again: the same bytes, so that the one byte codec writes
// what every killed run's checkpoint holds.
TEST(Simulation, CorpusCheckpointsSaveToTheSameBytes) {
  const auto corpus = std::filesystem::path(GS_SOURCE_DIR) / "tests/fuzz/corpus/checkpoint";
  for (const char* name : {"cohesive_dense.bin", "random_start.bin"}) {
    std::ifstream in(corpus / name, std::ios::binary);
    std::string bytes = "GSCKPT06" + std::string((std::istreambuf_iterator<char>(in)), {});
    const std::uint32_t crc = crc32(bytes.data(), bytes.size());
    bytes.append(reinterpret_cast<const char*>(&crc), sizeof crc);
    const std::string path = ::testing::TempDir() + "/gs-corpus.checkpoint", again = path + ".again";
    std::ofstream(path, std::ios::binary) << bytes;
    std::vector<std::int64_t> extra;
    Simulation::load_checkpoint(path, extra).save_checkpoint(again, extra);
    std::ifstream saved(again, std::ios::binary);
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(saved)), {}), bytes) << name;
  }
}

TEST(Simulation, ADamagedCheckpointIsAnErrorNeverAnotherRun) {
  // A flipped byte anywhere (the parameters, the grains, the list, the checksum itself) and a
  // cut tail are refused with InputError; the undamaged file loads.
  SimParameters p;
  p.grains = 200;
  Simulation a(p);
  for (int k = 0; k < 200; ++k) a.step();
  const std::string path = ::testing::TempDir() + "/gs-damaged.checkpoint";
  a.save_checkpoint(path, {7});
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 1000u);
  std::vector<std::int64_t> extra;
  EXPECT_NO_THROW(Simulation::load_checkpoint(path, extra));
  const std::string damaged = path + ".damaged";
  for (std::size_t offset : {std::size_t(9), std::size_t(100), bytes.size() / 2, bytes.size() - 30, bytes.size() - 1}) {
    std::string copy = bytes;
    copy[offset] = static_cast<char>(copy[offset] ^ 0x10);
    std::ofstream(damaged, std::ios::binary) << copy;
    EXPECT_THROW(Simulation::load_checkpoint(damaged, extra), InputError) << "byte " << offset;
  }
  std::ofstream(damaged, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  EXPECT_THROW(Simulation::load_checkpoint(damaged, extra), InputError);
}

TEST(ContactLaw, TotalForceCoulombLimitLetsAPulledContactSlideFreely) {
  // A cohesive contact near its largest traction: f_n < 0. With the limit on k_n h (default)
  // it keeps a tangential spring of up to μ k_n h; with the limit on the total force it has
  // none, and a pressed contact (f_n > 0) is limited by μ f_n.
  const auto law = ContactLaw(1e4, 5e3, 0.4, 0.1, 1.0).kernel();
  const auto total = ContactLaw(1e4, 5e3, 0.4, 0.1, 1.0, {.coulomb_total = true}).kernel();
  const PairConstants pair{1.0, 200.0};  // cohesion 200 sqrt(h)
  const double h = 1e-4, root = std::sqrt(h);
  double xi = 0.0;
  const auto pulled = law.evaluate(pair, h, root, 0.0, 1.0, 1e-3, true, xi);
  ASSERT_LT(pulled.normal_force, 0.0);
  EXPECT_DOUBLE_EQ(-pulled.tangential_force, 0.4 * 1e4 * h);  // capped at μ k_n h
  xi = 0.0;
  EXPECT_EQ(total.evaluate(pair, h, root, 0.0, 1.0, 1e-3, true, xi).tangential_force, 0.0);
  xi = 0.0;
  const auto pressed = total.evaluate(pair, 1e-2, 0.1, 0.0, 1.0, 1e-3, true, xi);
  ASSERT_GT(pressed.normal_force, 0.0);
  EXPECT_NEAR(-pressed.tangential_force, 0.4 * pressed.normal_force, 1e-12);
}

TEST(ContactLaw, WithoutDashpotPullASeparatingContactFeelsOnlyCohesion) {
  const auto law = ContactLaw(1e4, 5e3, 0.4, 0.1, 1.0).kernel();
  const auto clipping = ContactLaw(1e4, 5e3, 0.4, 0.1, 1.0, {.dashpot_pull = false}).kernel();
  const PairConstants pair{5.0, 100.0};
  const double h = 1e-3, root = std::sqrt(h), separating = -10.0;  // k_n h = 10, g_n dh/dt = −50
  double xi = 0.0;
  const auto pulls = law.evaluate(pair, h, root, separating, 0.0, 1e-6, true, xi);
  EXPECT_NEAR(pulls.normal_force, 10.0 - 50.0 - 100.0 * root, 1e-9);
  const auto clipped = clipping.evaluate(pair, h, root, separating, 0.0, 1e-6, true, xi);
  EXPECT_NEAR(clipped.normal_force, -100.0 * root, 1e-12);
  // Approaching, the clip changes nothing.
  EXPECT_NEAR(clipping.evaluate(pair, h, root, 10.0, 0.0, 1e-6, true, xi).normal_force, 10.0 + 50.0 - 100.0 * root, 1e-12);
}

TEST(ContactLaw, PairConstantsFollowTheReducedMassAndTheHarmonicDiameter) {
  // g_n = 2 ζ sqrt(m_ij k_n) and f_c = γ sqrt(2 d_ij h) (docs/model.md). Two equal grains of
  // mass 1 and radius 1/2: m_ij = 1/2, d_ij = 1. A grain paired with a much heavier one:
  // m_ij → its own mass; with a much larger one: d_ij → 4 r (twice its diameter).
  const ContactLaw law(1e4, 5e3, 0.4, 0.3, 2.0);
  const PairConstants equal = law.pair_constants(1.0, 1.0, 0.5, 0.5);
  EXPECT_NEAR(equal.damping, 2.0 * 0.3 * std::sqrt(0.5 * 1e4), 1e-12);
  EXPECT_NEAR(equal.cohesion, 2.0 * std::sqrt(2.0), 1e-12);
  const PairConstants wall = law.pair_constants(1.0, 1e12, 0.5, 1e12);
  EXPECT_NEAR(wall.damping, 2.0 * 0.3 * std::sqrt(1e4), 1e-9);
  EXPECT_NEAR(wall.cohesion, 2.0 * std::sqrt(2.0 * 2.0), 1e-9);
}

TEST(ContactLaw, RateResponseIsTheNormalForcesSlopeInTheRateAndZeroWhereClipped) {
  // The pressure control's gain is built from ∂f_n/∂(dh/dt) (docs/model.md, "Pressure
  // control"): the pair's g_n inside a contact, 0 where the no-pull variant clips the dashpot.
  const auto law = ContactLaw(1e4, 5e3, 0.4, 0.1, 1.0).kernel();
  const auto clipping = ContactLaw(1e4, 5e3, 0.4, 0.1, 1.0, {.dashpot_pull = false}).kernel();
  const PairConstants pair{5.0, 100.0};
  const double h = 1e-3, root = std::sqrt(h), dt = 1e-6, rate = 0.3, step = 1e-3;
  for (const auto& kernel : {law, clipping}) {
    double xi = 0.0;
    const auto a = kernel.evaluate(pair, h, root, rate, 0.0, dt, true, xi);
    const auto b = kernel.evaluate(pair, h, root, rate + step, 0.0, dt, true, xi);
    EXPECT_NEAR(a.rate_response, 5.0, 1e-12);
    EXPECT_NEAR((b.normal_force - a.normal_force) / step, a.rate_response, 1e-6);
  }
  double xi = 0.0;
  const auto pulled = clipping.evaluate(pair, h, root, -10.0, 0.0, dt, true, xi);  // k_n h + g_n dh/dt < 0
  const auto harder = clipping.evaluate(pair, h, root, -11.0, 0.0, dt, true, xi);
  EXPECT_EQ(pulled.rate_response, 0.0);
  EXPECT_EQ(harder.normal_force, pulled.normal_force);
}

TEST(CellControl, TheUpdateSolvesTheDashpotLoopThatTheExplicitOneFlips) {
  // A contact stress that answers the cell's rate as σ_yy = σ_e − G Ḣ/H (the dashpots), with
  // loop gain λ = G L/(g_P H) = 3. The explicit update Ḣ' = (σ_yy − P) L/g_P on last step's
  // σ_yy multiplies any error by −λ each step; the control's update lands on the solution of
  // Ḣ = (σ_e − G Ḣ/H − P) L/g_P, Ḣ = (σ_e − P) L/(g_P (1 + λ)), in one step.
  const double L = 40.0, H = 40.0, g_P = 50.0, dt = 1e-3, sigma_e = 1.2;
  const double G = 3.0 * g_P * H / L;
  const Box box(L, H, 0.0);
  const double solution = (sigma_e - 1.0) * L / (g_P * (1.0 + 3.0));
  CellControl control(g_P, 0.0, dt), plain(g_P, 0.0, dt);
  plain.set_rate_response(false);
  EXPECT_DOUBLE_EQ(control.loop_gain(box, G), 3.0);
  double rate = 0.0, explicit_rate = 0.0;
  std::vector<double> errors;
  for (int k = 0; k < 6; ++k) {
    control.next(box, sigma_e - G * rate / H, G, k, rate);
    EXPECT_NEAR(rate, solution, 1e-12 * std::abs(solution));
    plain.next(box, sigma_e - G * explicit_rate / H, G, k, explicit_rate);
    errors.push_back(explicit_rate - solution);
  }
  for (std::size_t k = 1; k < errors.size(); ++k) EXPECT_NEAR(errors[k] / errors[k - 1], -3.0, 1e-9);
  // Without contacts (G = 0) both are the plain law.
  double a = 0.0, b = 0.0;
  control.next(box, 1.5, 0.0, 0, a);
  plain.next(box, 1.5, 0.0, 0, b);
  EXPECT_EQ(a, 0.5 * L / g_P);
  EXPECT_EQ(a, b);
}

TEST(Simulation, ThePressureLoopGainIsTheDashpotsResponseOfAHandBuiltContact) {
  // Two grains at rest touching along y, overlap 0.01: σ_yy's dashpot part answers the
  // dilation rate as −g_n (n_y r_y)² / (L H) Ḣ/H, so λ = g_n r_y² / (g_P H²); a pair along x
  // does not answer it at all.
  SimParameters p = quiet_parameters();
  for (const bool along_y : {true, false}) {
    Frame f;
    f.box = Box(6.0, 6.0, 0.0);
    const double r = 0.99;
    f.position = along_y ? std::vector<Vec2>{{3.0, 2.5}, {3.0, 2.5 + r}} : std::vector<Vec2>{{2.5, 3.0}, {2.5 + r, 3.0}};
    f.velocity = {{0.0, 0.0}, {0.0, 0.0}};
    f.angular_velocity = {0.0, 0.0};
    f.radius = {0.5, 0.5};
    f.mass = {1.0, 1.0};
    f.id = {0, 1};
    Simulation s(p, f);
    const double g_n = 2.0 * s.scales().damping_ratio * std::sqrt(0.5 * p.stiffness);
    const double expected = along_y ? g_n * r * r / (p.pressure_damping * 36.0) : 0.0;
    EXPECT_NEAR(s.pressure_loop_gain(), expected, 1e-12) << (along_y ? "along y" : "along x");
  }
}

// Image counts (Frame::image, docs/trajectory-format.md "Image counts"): the unwrapped centres
// r + i_x a + i_y b move continuously and with the mean flow, through grains crossing every
// boundary and δ wrapping from L/2 to −L/2, and the compaction of the start.
TEST(Simulation, ImageCountsUnwrapContinuously) {
  SimParameters p;
  p.grains = 200;
  p.inertial_number = 0.3;
  Simulation s(p);
  Frame before = s.frame();
  ASSERT_EQ(before.image.size(), before.size());
  int offset_wraps = 0;
  double largest = 0.0;
  std::set<std::int64_t> crossed_x, crossed_y;
  const double rate = p.inertial_number;  // γ̇ = I in units of √(P/m)
  while (s.strain() < 10.0) {
    s.advance(100);
    const Frame after = s.frame();
    const double L = after.box.length(), h0 = before.box.height(), h1 = after.box.height();
    // The offset's change unwrapped: δ grows by γ̇ H dt, far less than L/2 in 100 steps.
    const double predicted = rate * 0.5 * (h0 + h1) * (after.time - before.time);
    double change = after.box.offset() - before.box.offset();
    const double wraps = std::nearbyint((predicted - change) / L);
    change += wraps * L;
    if (wraps != 0) ++offset_wraps;
    for (std::size_t k = 0; k < after.size(); ++k) {
      const Vec2 r0 = before.unwrapped(k), r1 = after.unwrapped(k);
      // The affine map of the cell between the two frames (the engine's mean flow
      // u_x = γ̇ (y − H/2) and the dilation about y = 0), then what is left.
      const Vec2 affine{r0.x + (r0.y / h0 - 0.5) * change, r0.y * h1 / h0};
      largest = std::max(largest, std::sqrt(norm2(r1 - affine)));
      if (after.image[k].x != before.image[k].x) crossed_x.insert(after.id[k]);
      if (after.image[k].y != before.image[k].y) crossed_y.insert(after.id[k]);
    }
    before = after;
  }
  EXPECT_GE(offset_wraps, 2);          // δ wrapped: i_x followed i_y
  EXPECT_GE(crossed_x.size(), 10u);    // grains crossed the sides
  EXPECT_GE(crossed_y.size(), 10u);    // and the top or bottom
  EXPECT_LT(largest, 0.5);             // no unwrapped centre jumps by a lattice vector (≥ L, H)
  EXPECT_GT(largest, 0.0);
}
