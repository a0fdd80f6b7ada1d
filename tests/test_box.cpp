#include <gtest/gtest.h>

#include <random>

#include "box.hpp"
#include "error.hpp"

using gs::Box;
using gs::ImageShift;
using gs::Vec2;

TEST(Box, RejectsNonPositiveOrNanEdges) {
  EXPECT_THROW(Box(-1.0, 1.0), gs::UsageError);
  EXPECT_THROW(Box(1.0, 0.0), gs::UsageError);
  EXPECT_THROW(Box(NAN, 1.0), gs::UsageError);
  EXPECT_THROW(Box(1.0, 1.0, NAN), gs::UsageError);
}

TEST(Box, OffsetIsWrappedIntoHalfOpenRange) {
  Box box(10.0, 5.0, 0.0);
  for (double delta : {-5.0, 4.999, 5.0, 17.0, -23.0, 1e6 + 0.3}) {
    box.set_offset(delta);
    EXPECT_GE(box.offset(), -5.0);
    EXPECT_LT(box.offset(), 5.0);
    const double shift = (delta - box.offset()) / 10.0;
    EXPECT_NEAR(shift, std::nearbyint(shift), 1e-9) << delta;
  }
}

TEST(Box, MinimumImageIsInvariantUnderLatticeTranslations) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double delta : {0.0, 1.3, -2.7, 4.999999, -5.0, 4.5}) {
    const Box box(10.0, 6.0, delta);
    const Vec2 a{box.length(), 0.0}, b{box.offset(), box.height()};
    for (int trial = 0; trial < 200; ++trial) {
      const Vec2 dr{u(rng) * 4.0, u(rng) * 2.9};  // inside the reduced zone
      const Vec2 ref = box.minimum_image(dr);
      for (int n = -2; n <= 2; ++n)
        for (int m = -2; m <= 2; ++m) {
          const Vec2 shifted = dr + double(n) * a + double(m) * b;
          const Vec2 image = box.minimum_image(shifted);
          EXPECT_NEAR(image.x, ref.x, 1e-9) << "delta " << delta << " n " << n << " m " << m;
          EXPECT_NEAR(image.y, ref.y, 1e-9);
        }
      EXPECT_LE(std::abs(ref.y), box.height() / 2 + 1e-12);
      EXPECT_LE(std::abs(ref.x), box.length() / 2 + 1e-12);
    }
  }
}

TEST(Box, MinimumImageIsTheShortestLatticeVectorForShortSeparations) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Box box(12.0, 9.0, 5.7);
  const Vec2 a{box.length(), 0.0}, b{box.offset(), box.height()};
  for (int trial = 0; trial < 500; ++trial) {
    const Vec2 r1{u(rng) * 12.0, u(rng) * 9.0}, r2{u(rng) * 12.0, u(rng) * 9.0};
    const Vec2 image = box.minimum_image(r2 - r1);
    double best = 1e300;
    for (int n = -3; n <= 3; ++n)
      for (int m = -3; m <= 3; ++m) best = std::min(best, norm(r2 - r1 + double(n) * a + double(m) * b));
    // Exact for separations below half the smaller cell width (the interaction contract).
    if (best < 4.0) {
      EXPECT_NEAR(norm(image), best, 1e-9);
    }
  }
}

TEST(Box, WrapIsIdempotentAndReportsItsCrossings) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  for (double delta : {0.0, 2.5, -4.999, 4.9999999}) {
    const Box box(10.0, 7.0, delta);
    for (int trial = 0; trial < 500; ++trial) {
      const Vec2 start{u(rng), u(rng)};
      Vec2 r = start;
      const auto c = box.wrap(r);
      EXPECT_TRUE(box.contains(r)) << r.x << " " << r.y;
      // The jump is exactly c.x lattice vectors a plus c.y vectors b.
      const Vec2 jump = start - r;
      EXPECT_NEAR(jump.y, c.y * box.height(), 1e-9);
      EXPECT_NEAR(jump.x, c.x * box.length() + c.y * box.offset(), 1e-9);
      Vec2 again = r;
      EXPECT_EQ(box.wrap(again), (gs::Crossings{0, 0}));
      EXPECT_EQ(again, r);
    }
  }
}

TEST(Box, WrapHandlesValuesJustBelowZero) {
  const Box box(10.0, 7.0, 3.0);
  for (Vec2 start : {Vec2{-1e-17, -1e-17}, Vec2{5.0, -1e-300}, Vec2{10.0 - 1e-16, 7.0}}) {
    Vec2 r = start;
    const auto c = box.wrap(r);
    EXPECT_TRUE(box.contains(r)) << r.x << " " << r.y;
    EXPECT_NEAR(start.y - r.y, c.y * box.height(), 1e-12);
    EXPECT_NEAR(start.x - r.x, c.x * box.length() + c.y * box.offset(), 1e-12);
  }
}

TEST(Box, FractionalCoordinatesRoundTrip) {
  const Box box(10.0, 7.0, -3.3);
  for (Vec2 r : {Vec2{0.0, 0.0}, Vec2{9.9, 6.9}, Vec2{3.0, 2.0}}) {
    const Vec2 s = box.to_fractional(r);
    const Vec2 back = box.from_fractional(s);
    EXPECT_NEAR(back.x, r.x, 1e-12);
    EXPECT_NEAR(back.y, r.y, 1e-12);
  }
  // The lattice vector b has fractional coordinates (0, 1).
  const Vec2 sb = box.to_fractional({box.offset(), box.height()});
  EXPECT_NEAR(sb.x, 0.0, 1e-15);
  EXPECT_NEAR(sb.y, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(box.area(), 70.0);
}

TEST(Box, MinimumImageShiftIsTheLatticeVectorThatMinimumImageAdds) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  const Box box(7.0, 5.0, 2.9);
  for (int k = 0; k < 1000; ++k) {
    const Vec2 dr{u(rng), u(rng)};
    const Vec2 image = dr + box.lattice_vector(box.minimum_image_shift(dr));
    const Vec2 expected = box.minimum_image(dr);
    EXPECT_NEAR(image.x, expected.x, 1e-12);
    EXPECT_NEAR(image.y, expected.y, 1e-12);
    // And shift_between recovers a translation from the copy it made.
    const ImageShift t{static_cast<int>(k % 7) - 3, static_cast<int>(k % 5) - 2};
    EXPECT_EQ(box.shift_between(dr, dr + box.lattice_vector(t)), t);
  }
}
