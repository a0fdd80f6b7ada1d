// Clusters, voids and profiles on configurations built by hand, where the answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "clusters.hpp"
#include "error.hpp"
#include "fixtures.hpp"
#include "periodic_components.hpp"
#include "profile.hpp"
#include "rheology.hpp"
#include "rheology_report.hpp"
#include "tessellation.hpp"

using namespace gs;
using namespace gs::analyze;

namespace {

/// A frame of grains of radius r at the given positions (wrapped into the cell), at rest.
Frame grains_at(const Box& box, const std::vector<Vec2>& at, double r, double strain = 0.0) {
  Frame f;
  f.box = box;
  f.strain = strain;
  f.time = strain;
  for (std::size_t k = 0; k < at.size(); ++k) {
    Vec2 p = at[k];
    box.wrap(p);
    f.position.push_back(p);
    f.velocity.push_back({0.0, 0.0});
    f.angular_velocity.push_back(0.0);
    f.radius.push_back(r);
    f.mass.push_back(1.0);
    f.id.push_back(static_cast<std::int64_t>(k));
  }
  return f;
}

/// Every overlapping pair (minimum image) as a contact, f_n = 1e4 h − pull (pull > 0: tensile).
void add_touching_contacts(Frame& f, double pull = 0.0) {
  f.contacts.clear();
  for (std::uint32_t i = 0; i < f.size(); ++i)
    for (std::uint32_t j = i + 1; j < f.size(); ++j) {
      const double h = f.radius[i] + f.radius[j] - norm(f.box.minimum_image(f.position[j] - f.position[i]));
      if (h > 0) f.contacts.push_back(i, j, 1e4 * h - pull, 0.0, h);
    }
}

/// A chain of n grains from p0 along the lattice vector b of the box, n steps per b: its last
/// grain touches the image of its first one above, shifted by δ.
std::vector<Vec2> chain_along_b(const Box& box, Vec2 p0, int n) {
  std::vector<Vec2> at;
  const Vec2 b{box.offset(), box.height()};
  for (int k = 0; k < n; ++k) at.push_back(p0 + (double(k) / n) * b);
  return at;
}

}  // namespace

TEST(PeriodicComponents, LoopsWithANetTranslationGiveTheWrapLattice) {
  PeriodicComponents strip(3);
  strip.bond(0, 1, {});
  strip.bond(1, 2, {});
  strip.bond(2, 0, {1, 0});  // back to 0's image one cell to the right
  strip.finish();
  ASSERT_EQ(strip.count(), 1u);
  EXPECT_EQ(strip.components()[0].wrap_rank, 1);
  EXPECT_TRUE(strip.components()[0].spans_x);
  EXPECT_FALSE(strip.components()[0].spans_y);

  PeriodicComponents sheet(4);
  sheet.bond(0, 1, {});
  sheet.bond(1, 0, {1, 0});
  sheet.bond(2, 3, {0, 1});
  sheet.bond(1, 2, {});
  sheet.bond(3, 1, {2, 1});  // with (0,1) and (1,0) already: nothing new, still rank 2
  sheet.bond(3, 2, {-1, -2});
  sheet.finish();
  ASSERT_EQ(sheet.count(), 1u);
  EXPECT_EQ(sheet.components()[0].wrap_rank, 2);
  EXPECT_TRUE(sheet.components()[0].spans_x && sheet.components()[0].spans_y);

  PeriodicComponents finite(4);  // a closed loop with no net translation, and a lone node
  finite.bond(0, 1, {1, 0});
  finite.bond(1, 2, {0, 0});
  finite.bond(2, 0, {-1, 0});
  finite.finish();
  ASSERT_EQ(finite.count(), 2u);
  EXPECT_EQ(finite.components()[0].wrap_rank, 0);
  EXPECT_EQ(finite.components()[0].size, 3u);
  EXPECT_EQ(finite.labels()[3], 1u);
}

TEST(Clusters, AChainPercolatesOnlyThroughTheShiftedImage) {
  // Along b = (δ, H) the chain closes on its own image above: it spans the cell in y. The
  // same grains in a cell without shift end 2.7 d away from the image of their first grain.
  const Box sheared(10.0, 4.0, 3.0), plain(10.0, 4.0, 0.0);
  const auto at = chain_along_b(sheared, {1.0, 0.5}, 10);  // steps of 0.5 d, radius 0.3
  for (const Box& box : {sheared, plain}) {
    Frame f = grains_at(box, at, 0.3);
    add_touching_contacts(f);
    ContactClusters c(BondRule::contact);
    c.add(f);
    c.finish();
    ASSERT_EQ(c.components().size(), 1u);
    const bool shifted = box.offset() != 0.0;
    EXPECT_EQ(c.frames()[0].percolates_y, shifted);
    EXPECT_FALSE(c.frames()[0].percolates_x);
    EXPECT_EQ(c.components()[0].wrap_rank, shifted ? 1 : 0);
    EXPECT_DOUBLE_EQ(c.frames()[0].percolating_fraction, shifted ? 1.0 : 0.0);
  }
}

TEST(Clusters, TwoGroupsTouchingAcrossTheBoundariesAreOneFiniteCluster) {
  // Group A at the left edge touches group B at the right edge through x; group C at the top
  // touches A through the sheared boundary, its image below shifted by −δ.
  const Box box(10.0, 6.0, 2.5);
  std::vector<Vec2> at{{0.2, 3.0}, {0.7, 3.0},                // A
                       {9.7, 3.0}, {9.2, 3.0},                // B, across x = 0
                       {0.7 + 2.5, 5.9}, {1.2 + 2.5, 5.9},    // C: its image is at (0.7, −0.1)
                       {0.7, 0.4}, {0.7, 0.9}, {0.7, 1.4}, {0.7, 1.9}, {0.7, 2.4}, {0.7, 2.7}};  // A's column
  Frame f = grains_at(box, at, 0.3);
  add_touching_contacts(f);
  ContactClusters c(BondRule::contact);
  c.add(f);
  c.finish();
  ASSERT_EQ(c.components().size(), 1u);
  EXPECT_EQ(c.components()[0].size, at.size());
  EXPECT_EQ(c.components()[0].wrap_rank, 0);
  EXPECT_FALSE(c.frames()[0].percolates_x || c.frames()[0].percolates_y);
  EXPECT_EQ(c.frames()[0].largest, at.size());
}

TEST(Clusters, ARowAlongTheFlowSpansXAndTheMassWeightedSizeCountsEveryGrain) {
  const Box box(8.0, 8.0, 1.7);
  std::vector<Vec2> at;
  for (int k = 0; k < 16; ++k) at.push_back({0.25 + 0.5 * k, 2.0});  // the row
  for (int k = 0; k < 4; ++k) at.push_back({1.0 + 1.7 * k, 6.0});    // four lone grains
  Frame f = grains_at(box, at, 0.3);
  add_touching_contacts(f);
  ContactClusters c(BondRule::contact);
  c.add(f);
  c.finish();
  const auto& frame = c.frames()[0];
  EXPECT_TRUE(frame.percolates_x);
  EXPECT_FALSE(frame.percolates_y);
  EXPECT_EQ(frame.clusters, 1u);  // lone grains are clusters of size 1, not counted here
  EXPECT_DOUBLE_EQ(frame.mass_weighted_size, (16.0 * 16 + 4 * 1.0) / 20.0);
  EXPECT_DOUBLE_EQ(frame.largest_fraction, 16.0 / 20.0);
  EXPECT_DOUBLE_EQ(c.size_histogram()[1], 4.0);
  EXPECT_DOUBLE_EQ(c.size_histogram()[16], 1.0);
}

TEST(Clusters, TensileRuleBondsOnlyContactsThatPull) {
  const Box box(10.0, 10.0, 0.0);
  Frame f = grains_at(box, {{2.0, 2.0}, {2.5, 2.0}, {3.0, 2.0}}, 0.3);
  add_touching_contacts(f);            // overlap 0.1: f_n = 1000 > 0
  f.contacts.normal_force[1] = -0.5;  // the second contact pulls
  ContactClusters c(BondRule::tensile);
  c.add(f);
  c.finish();
  EXPECT_EQ(c.frames()[0].largest, 2u);
  EXPECT_EQ(c.labels()[1], c.labels()[2]);
  EXPECT_NE(c.labels()[0], c.labels()[1]);
}

TEST(Clusters, LastingRuleWaitsForTheDurationAndRestartsAfterABreak) {
  const Box box(10.0, 10.0, 0.0);
  ContactClusters c(BondRule::lasting, 0.25);
  // Frames every 0.1 of strain; the pair touches in frames 0–3, breaks in 4, touches in 5–8.
  for (int t = 0; t <= 8; ++t) {
    Frame f = grains_at(box, {{2.0, 2.0}, {t == 4 ? 3.0 : 2.5, 2.0}}, 0.3, 0.1 * t);
    add_touching_contacts(f);
    c.add(f);
  }
  c.finish();
  // Frames 0-2 come less than the duration after the first frame: not counted (their bonds
  // are unknown); from frame 3 on the pair bonds once it has touched for 0.25.
  EXPECT_EQ(c.frames_without_history(), 3u);
  std::vector<std::size_t> largest;
  for (const auto& f : c.frames()) largest.push_back(f.largest);
  EXPECT_EQ(largest, (std::vector<std::size_t>{2, 1, 1, 1, 1, 2}));
}

TEST(Clusters, LastingBondsKeepTheHistoryBeforeTheFirstFrameAnalysed) {
  // A pair touching in every frame (every 0.1 of strain). Analysed from strain 0.5 with a
  // duration of 0.25: with the frames before the start primed it is one cluster from the first
  // frame analysed on; without them the first three analysed frames have no history.
  const Box box(10.0, 10.0, 0.0);
  auto frame = [&](int t) {
    Frame f = grains_at(box, {{2.0, 2.0}, {2.5, 2.0}}, 0.3, 0.1 * t);
    add_touching_contacts(f);
    return f;
  };
  ContactClusters primed(BondRule::lasting, 0.25, 2), bare(BondRule::lasting, 0.25, 2);
  for (int t = 0; t < 5; ++t) primed.prime(frame(t));
  for (int t = 5; t <= 12; ++t) {
    EXPECT_TRUE(primed.add(frame(t)));
    EXPECT_EQ(bare.add(frame(t)), t >= 8);
  }
  primed.finish();
  bare.finish();
  EXPECT_EQ(primed.frames().size(), 8u);
  EXPECT_EQ(primed.frames_without_history(), 0u);
  for (const auto& f : primed.frames()) EXPECT_EQ(f.largest, 2u);
  EXPECT_EQ(bare.frames().size(), 5u);
  EXPECT_EQ(bare.frames_without_history(), 3u);
  // The pair lives through every frame analysed: its lifetime is unknown (censored), not 0.
  EXPECT_EQ(primed.lifetimes().completed, 0u);
  EXPECT_EQ(primed.lifetimes().censored, 1u);
  // Primed frames must come in order, before the added ones.
  EXPECT_THROW(primed.prime(frame(3)), InputError);
}

TEST(Clusters, ALifetimeRunsFromTheFirstFrameOfAClusterToTheFirstWithout) {
  // Twelve grains in a row: apart in frames 0 and 5–6, together in frames 1–4; a lifetime of
  // 4 frame intervals. A second row together in every frame is censored.
  const Box box(30.0, 10.0, 0.0);
  ContactClusters c(BondRule::contact, 0.0, 10);
  for (int t = 0; t <= 6; ++t) {
    std::vector<Vec2> at;
    const double spacing = (t >= 1 && t <= 4) ? 0.5 : 0.8;
    for (int k = 0; k < 12; ++k) at.push_back({1.0 + spacing * k, 2.0});
    for (int k = 0; k < 12; ++k) at.push_back({1.0 + 0.5 * k, 7.0});
    Frame f = grains_at(box, at, 0.3, 0.1 * t);
    add_touching_contacts(f);
    c.add(f);
  }
  c.finish();
  const auto& life = c.lifetimes();
  EXPECT_EQ(life.completed, 1u);
  EXPECT_EQ(life.censored, 1u);
  EXPECT_NEAR(life.mean, 0.4, 1e-12);
  EXPECT_NEAR(life.size_weighted_mean, 0.4, 1e-12);
  // Tracked grains at frames 0..5 whose cluster goes on: the always-row 6 times of 6, the
  // other row 3 times (frames 1→2, 2→3, 3→4) of 4.
  EXPECT_NEAR(life.survival_per_frame, (6 * 12.0 + 3 * 12.0) / (6 * 12.0 + 4 * 12.0), 1e-12);
}

TEST(Clusters, FramesOutOfOrderAreAnError) {
  const Box box(10.0, 10.0, 0.0);
  ContactClusters c(BondRule::contact);
  c.add(grains_at(box, {{1.0, 1.0}}, 0.3, 1.0));
  EXPECT_THROW(c.add(grains_at(box, {{1.0, 1.0}}, 0.3, 0.5)), InputError);
  EXPECT_THROW(ContactClusters(BondRule::lasting, -1.0), UsageError);
  EXPECT_THROW(parse_bond_rule("all"), UsageError);
}

namespace {

/// A slightly jittered square lattice of spacing 1 (radius 0.45) in an L × H cell under shear
/// offset δ, leaving empty the rows with y in the gap [gap_from, gap_to).
Frame lattice_with_gap(double length, double height, double offset, double gap_from, double gap_to) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  std::vector<Vec2> at;
  for (double y = 0.5; y < height; y += 1.0)
    for (double x = 0.5; x < length; x += 1.0)
      if (!(y >= gap_from && y < gap_to)) at.push_back({x + jitter(rng), y + jitter(rng)});
  return grains_at(Box(length, height, offset), at, 0.45);
}

}  // namespace

TEST(Voids, AnEmptyBandIsOneVoidLayerAlongTheFlow) {
  const Frame f = lattice_with_gap(12.0, 12.0, 0.0, 5.0, 7.0);  // rows 5.5 and 6.5 empty
  RadicalTessellation t;
  t.compute(f);
  VoidRegions v(0.5);
  v.add(f, t);
  const auto& frame = v.frames()[0];
  EXPECT_EQ(frame.voids, 1u);
  EXPECT_TRUE(frame.spans_x);
  EXPECT_FALSE(frame.spans_y);
  // The void is the two rows of cells bordering the gap: the 2 × 12 × 1 of their own lattice
  // cells plus the 2 × 12 of the gap, a third of the cell.
  EXPECT_NEAR(frame.void_fraction, 48.0 / 144.0, 0.02);
  EXPECT_NEAR(frame.largest_area, 48.0, 3.0);
}

TEST(Voids, ADenseLatticeHasNoVoidAndAVerticalGapSpansYThroughTheShift) {
  const Frame dense = lattice_with_gap(12.0, 12.0, 3.0, -1.0, -1.0);
  RadicalTessellation t;
  t.compute(dense);
  VoidRegions v(0.5);
  v.add(dense, t);
  EXPECT_EQ(v.frames()[0].voids, 0u);
  EXPECT_DOUBLE_EQ(v.frames()[0].void_fraction, 0.0);

  // An empty column, in a cell without shift, so the column meets itself across the top: a
  // void that spans y but not x.
  std::vector<Vec2> at;
  for (double y = 0.5; y < 12.0; y += 1.0)
    for (double x = 0.5; x < 12.0; x += 1.0)
      if (!(x > 5.0 && x < 7.0)) at.push_back({x + 0.01 * std::sin(7 * x + y), y + 0.01 * std::cos(3 * x * y)});
  const Frame column = grains_at(Box(12.0, 12.0, 0.0), at, 0.45);
  t.compute(column);
  VoidRegions w(0.5);
  w.add(column, t);
  EXPECT_EQ(w.frames()[0].voids, 1u);
  EXPECT_TRUE(w.frames()[0].spans_y);
  EXPECT_FALSE(w.frames()[0].spans_x);
}

namespace {

/// Grains on a jittered square lattice moving with the velocity profile u(s) γ̇ H, s = y / H.
template <class Profile>
Frame moving_lattice(double rate, Profile u, double strain, unsigned seed) {
  Frame f = lattice_with_gap(20.0, 40.0, 0.0, -1.0, -1.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (std::size_t k = 0; k < f.size(); ++k) {
    f.velocity[k] = {u(f.position[k].y / f.box.height()) * rate * f.box.height() + jitter(rng), jitter(rng)};
  }
  f.strain = strain;
  f.time = strain / rate;
  return f;
}

}  // namespace

TEST(Profile, ALinearProfileIsHomogeneousWithTheImposedShearRate) {
  const double rate = 0.1;
  FlowProfile p(rate, {.bins = 8, .window = 1.0});
  for (int t = 0; t < 4; ++t) p.add(moving_lattice(rate, [](double s) { return s - 0.5; }, 0.5 * t, t));
  p.finish();
  for (std::size_t b = 0; b < p.bins(); ++b) EXPECT_NEAR(p.shear_rate()[b], 1.0, 0.01) << b;
  EXPECT_LT(p.localisation(), 0.05);
  EXPECT_EQ(p.state(), "homogeneous");
  EXPECT_EQ(p.windows().size(), 2u);
}

TEST(Profile, AShearBandIsLocalised) {
  // All the shear in s ∈ [0.375, 0.625): local rate 4 there, 0 elsewhere (RMS of g − 1:
  // sqrt(0.25 · 9 + 0.75 · 1) = sqrt 3).
  const double rate = 0.1;
  auto band = [](double s) { return s < 0.375 ? 0.0 : s < 0.625 ? 4.0 * (s - 0.375) : 1.0; };
  FlowProfile p(rate, {.bins = 8, .window = 5.0});
  for (int t = 0; t < 4; ++t) p.add(moving_lattice(rate, band, 0.5 * t, t));
  p.finish();
  EXPECT_EQ(p.state(), "localised");
  EXPECT_NEAR(p.shear_rate()[0], 0.0, 0.02);
  EXPECT_NEAR(p.shear_rate()[7], 0.0, 0.02);  // across the cell's edge: u(1) = u(0) + 1
  // The central difference spreads the band over its neighbour bins: g = 0, 0, 1, 3, 3, 1,
  // 0, 0, whose RMS of g − 1 is sqrt(3/2), short of the exact sqrt(3).
  EXPECT_NEAR(p.localisation(), std::sqrt(1.5), 0.02);
}

TEST(Profile, AnEmptyLayerIsAFracture) {
  Frame f = lattice_with_gap(20.0, 40.0, 0.0, 16.0, 24.0);  // bins 4 and 5 of 10 empty
  for (std::size_t k = 0; k < f.size(); ++k) f.velocity[k] = {0.1 * (f.position[k].y - 20.0), 0.0};
  FlowProfile p(0.1, {.bins = 10, .window = 1.0});
  p.add(f);
  p.finish();
  EXPECT_EQ(p.state(), "fractured");
  EXPECT_LT(p.loosest_ratio(), 0.01);
  EXPECT_EQ(p.windows()[0].loosest_bin, 4u);  // the first of the two empty bins
}

TEST(Profile, StripsHoldEveryGrainsAreaAndTheBinStressesAverageToTheCellStress) {
  // Random grains in a sheared cell, contacts from their overlaps, random velocities.
  const Box box(15.0, 12.0, -4.2);
  Frame f = test::random_frame(150, 0, box, 0, 3);
  add_touching_contacts(f, 0.3);
  for (std::size_t c = 0; c < f.contacts.size(); ++c) f.contacts.tangential_force[c] = 0.1 * std::sin(double(c));
  ASSERT_GT(f.contacts.size(), 20u);
  const double rate = 0.2;
  FlowProfile p(rate, {.bins = 7});
  p.add(f);
  p.finish();
  double area = 0.0, nu = 0.0, sxy = 0.0, syy = 0.0;
  for (double r : f.radius) area += std::numbers::pi * r * r;
  for (std::size_t b = 0; b < p.bins(); ++b) {
    nu += p.solid_fraction()[b] / double(p.bins());
    sxy += p.shear_stress()[b] / double(p.bins());
    syy += p.normal_stress()[b] / double(p.bins());
  }
  EXPECT_NEAR(nu, area / box.area(), 1e-12);
  double cell_xy = 0.0, cell_yy = 0.0;
  for (std::size_t c = 0; c < f.contacts.size(); ++c) {
    const Vec2 dr = box.minimum_image(f.position[f.contacts.j[c]] - f.position[f.contacts.i[c]]);
    const Vec2 n = (1.0 / norm(dr)) * dr;
    const Vec2 force = f.contacts.normal_force[c] * n + f.contacts.tangential_force[c] * perp(n);
    cell_xy += force.x * dr.y;
    cell_yy += force.y * dr.y;
  }
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Vec2 dv{f.velocity[k].x - rate * (f.position[k].y - 0.5 * box.height()), f.velocity[k].y};
    cell_xy += f.mass[k] * dv.x * dv.y;
    cell_yy += f.mass[k] * dv.y * dv.y;
  }
  EXPECT_NEAR(sxy, cell_xy / box.area(), 1e-12 * std::abs(cell_yy));
  EXPECT_NEAR(syy, cell_yy / box.area(), 1e-12 * std::abs(cell_yy));
}

TEST(Rheology, AReportReadsBackAsTheRheologyThatWroteIt) {
  Rheology r;
  r.source = "run \"A\".h5";
  r.inertial_number = 0.1;
  r.measured_inertial_number = 0.1000000000000000055511151231257827;
  r.cohesion_number = 20;
  r.steady_strain = 3.25;
  r.solid_fraction = {0.61234567890123456, 1.5e-4, 0};
  r.pressure = {1.0001, 0.02, 0};
  r.shear_stress = {0.9, 0.03, 0};
  r.friction = {0.9 / 1.0001, 0.004, 0};
  r.coordination = {3.1, 0.01, 0};
  r.steady = true;
  r.verdict = "steady";
  r.flow_state = "localised";
  r.flow_verdict = "localised: index 0.9";
  r.localisation = 0.9;
  r.loosest_ratio = NAN;  // written as null
  test::TempDir dir;
  const std::string path = dir / "r.json";
  {
    std::ofstream out(path);
    out << rheology_json(r) << "\n";
  }
  const Rheology back = rheology_from_report(path);
  EXPECT_EQ(back.source, r.source);
  EXPECT_EQ(back.solid_fraction.mean, r.solid_fraction.mean);  // full precision
  EXPECT_EQ(back.friction.error, r.friction.error);
  EXPECT_EQ(back.measured_inertial_number, r.measured_inertial_number);
  EXPECT_EQ(back.flow_state, "localised");
  EXPECT_FALSE(back.law_point());
  EXPECT_TRUE(std::isnan(back.loosest_ratio));
  {
    std::ofstream out(path);
    out << "{\"source\": \"x\"}\n";
  }
  try {
    rheology_from_report(path);
    FAIL() << "a report without its items must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("inertial_number"), std::string::npos) << e.what();
  }
}
