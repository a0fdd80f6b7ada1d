#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "error.hpp"
#include "fixtures.hpp"
#include "tessellation.hpp"

using namespace gs;
using gs::analyze::RadicalTessellation;

namespace {

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

/// Equal disks of radius 0.5 on a side × side square lattice of pitch 1.5 filling its cell.
Frame square_lattice(int side) {
  Frame f = test::deposit(0, Box(1.5 * side, 1.5 * side, 0.0), 0.5, 1);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      f.position.push_back({1.5 * i + 0.75, 1.5 * j + 0.75});
      f.velocity.push_back({});
      f.angular_velocity.push_back(0.0);
      f.radius.push_back(0.5);
      f.mass.push_back(1.0);
      f.id.push_back(i * side + j);
    }
  return f;
}

}  // namespace

TEST(Tessellation, AreasSumToBoxAreaUnderShear) {
  for (double delta : {0.0, 2.345, -7.4999999, 7.4999999}) {
    for (double height : {14.0, 16.5}) {
      const Frame f = test::deposit(180, Box(15.0, height, delta), 0.5, 3);
      RadicalTessellation t;
      t.compute(f);
      EXPECT_NEAR(sum(t.areas()), f.box.area(), 1e-10 * f.box.area()) << delta << " " << height;
      EXPECT_LT(t.area_error(), 1e-10);
      EXPECT_EQ(t.hidden_count(), 0u);
    }
  }
}

TEST(Tessellation, CellAreasMatchBruteForcePowerCells) {
  for (double delta : {0.0, 1.7, -4.9}) {
    const Frame f = test::deposit(40, Box(10.0, 9.0, delta), 0.5, 11);
    RadicalTessellation t;
    t.compute(f);
    const auto reference = gs::analyze::brute_force_power_areas(f);
    for (std::size_t k = 0; k < f.size(); ++k)
      EXPECT_NEAR(t.areas()[k], reference[k], 1e-9) << "grain " << k << " delta " << delta;
  }
}

TEST(Tessellation, EqualDisksOnASquareLatticeHaveSquareCells) {
  const Frame f = square_lattice(8);
  RadicalTessellation t;
  t.compute(f);
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_NEAR(t.areas()[k], 2.25, 1e-12);
    EXPECT_NEAR(t.solid_fractions()[k], std::numbers::pi * 0.25 / 2.25, 1e-12);
  }
}

TEST(Tessellation, InvariantUnderTranslationAndPermutation) {
  const Frame f = test::deposit(100, Box(12.0, 11.0, 3.3), 0.5, 5);
  RadicalTessellation t;
  t.compute(f);
  Frame moved = f;
  for (auto& r : moved.position) {
    r += Vec2{4.321, 2.5};
    moved.box.wrap(r);
  }
  RadicalTessellation tm;
  tm.compute(moved);
  Frame permuted = f;
  std::vector<std::size_t> order(f.size());
  std::iota(order.begin(), order.end(), 0);
  std::reverse(order.begin(), order.end());
  for (std::size_t k = 0; k < f.size(); ++k) {
    permuted.position[k] = f.position[order[k]];
    permuted.radius[k] = f.radius[order[k]];
  }
  RadicalTessellation tp;
  tp.compute(permuted);
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_NEAR(tm.areas()[k], t.areas()[k], 1e-9);
    EXPECT_NEAR(tp.areas()[k], t.areas()[order[k]], 1e-9);
  }
}

TEST(Tessellation, StronglyOverlappingDisksGiveReportedHiddenGrainsNotNan) {
  Frame f = test::deposit(60, Box(10.0, 10.0, 1.0), 0.4, 8);
  // A small disk deep inside a large one has an empty power cell.
  f.radius[0] = 1.0;
  f.radius[1] = 0.1;
  f.position[1] = f.position[0] + Vec2{0.2, 0.1};
  f.box.wrap(f.position[1]);
  RadicalTessellation t;
  t.compute(f);
  EXPECT_GE(t.hidden_count(), 1u);
  EXPECT_EQ(t.areas()[1], 0.0);
  for (double nu : t.solid_fractions()) EXPECT_TRUE(std::isfinite(nu));
  EXPECT_NEAR(sum(t.areas()), f.box.area(), 1e-10 * f.box.area());
}

TEST(Tessellation, TooSmallMarginIsReportedNotWrong) {
  const Frame f = test::deposit(100, Box(12.0, 12.0, 2.0), 0.3, 2);  // dilute: big cells
  RadicalTessellation t(0.05);
  EXPECT_THROW(t.compute(f), InputError);
  EXPECT_THROW(RadicalTessellation(-1.0), UsageError);
  RadicalTessellation automatic;  // widens the margin until every cell verifies
  automatic.compute(f);
  EXPECT_GT(automatic.used_margin(), 0.05);
  EXPECT_LT(automatic.area_error(), 1e-10);
}

TEST(Tessellation, LocateFindsTheCellOfSmallestPowerDistance) {
  const Frame f = test::deposit(120, Box(12.0, 11.0, 2.7), 0.5, 12);
  RadicalTessellation t;
  t.compute(f);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec2 r{u(rng) * 12.0, u(rng) * 11.0};
    double best = 1e300;
    std::size_t owner = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      const double d = norm2(f.box.minimum_image(f.position[k] - r)) - f.radius[k] * f.radius[k];
      if (d < best) { best = d; owner = k; }
    }
    EXPECT_EQ(t.locate(r), owner) << trial;
  }
}

TEST(Tessellation, InexactConstructionsAgreeWithExactOnes) {
  // Sheared random packings, and a square lattice where every cell vertex is shared by four
  // cocircular disks (the degenerate case of the predicates).
  for (double delta : {0.0, 3.3}) {
    const Frame f = test::deposit(300, Box(18.0, 17.0, delta), 0.6, 21);
    RadicalTessellation t;
    t.compute(f);
    const auto exact = gs::analyze::exact_power_areas(f);
    for (std::size_t k = 0; k < f.size(); ++k)
      EXPECT_NEAR(t.areas()[k], exact[k], 1e-12 * exact[k]) << "grain " << k;
  }
  for (double area : gs::analyze::exact_power_areas(square_lattice(6))) EXPECT_EQ(area, 2.25);
}

TEST(Tessellation, CoincidentCentresHideOneGrainAndKeepTheAreaSum) {
  Frame f = test::deposit(50, Box(10.0, 10.0, 0.5), 0.4, 4);
  f.position[1] = f.position[0];
  f.radius[1] = f.radius[0];
  RadicalTessellation t;
  t.compute(f);
  EXPECT_EQ(t.hidden_count(), 1u);
  EXPECT_TRUE(t.areas()[0] == 0.0 || t.areas()[1] == 0.0);
  EXPECT_GT(t.areas()[0] + t.areas()[1], 0.0);
  EXPECT_NEAR(sum(t.areas()), f.box.area(), 1e-10 * f.box.area());
  for (double nu : t.solid_fractions()) EXPECT_TRUE(std::isfinite(nu));
}
