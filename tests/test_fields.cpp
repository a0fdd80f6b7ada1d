// Coarse-grained fields (analyze/analyses/fields.hpp, docs/fields.md) against frames whose
// fields are known: the maps integrate to the cell's totals, a lattice gives its own density
// and stress, grains on the mean flow carry no kinetic stress, and a grain near the top of a
// sheared cell spreads into the bottom rows shifted by δ.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "error.hpp"
#include "fields.hpp"
#include "fixtures.hpp"

using namespace gs;
using namespace gs::analyze;

namespace {

/// A square lattice of spacing a in an L × H cell, every grain radius r and mass 1, each
/// touching its right neighbour with a normal force f, velocities on the mean flow γ̇ (y − H/2).
Frame lattice(std::size_t columns, std::size_t rows, double a, double r, double f, double rate, double offset = 0.0) {
  Frame frame;
  frame.box = Box(columns * a, rows * a, offset);
  for (std::size_t b = 0; b < rows; ++b)
    for (std::size_t c = 0; c < columns; ++c) {
      const Vec2 p{(c + 0.5) * a, (b + 0.5) * a};
      frame.position.push_back(p);
      frame.velocity.push_back({rate * (p.y - 0.5 * frame.box.height()), 0.0});
      frame.angular_velocity.push_back(0.0);
      frame.radius.push_back(r);
      frame.mass.push_back(1.0);
      frame.id.push_back(static_cast<std::int64_t>(frame.id.size()));
    }
  for (std::size_t b = 0; b < rows; ++b)
    for (std::size_t c = 0; c < columns; ++c) {
      const auto i = static_cast<std::uint32_t>(b * columns + c), j = static_cast<std::uint32_t>(b * columns + (c + 1) % columns);
      frame.contacts.push_back(std::min(i, j), std::max(i, j), i < j ? f : f, 0.0, 2 * r - a);
    }
  return frame;
}

double spread(const std::vector<double>& v, double mean) {
  double worst = 0;
  for (double x : v) worst = std::max(worst, std::abs(x - mean));
  return worst;
}

}  // namespace

TEST(Fields, MapsIntegrateToTheCellsTotals) {
  for (Kernel kernel : {Kernel::gaussian, Kernel::lucy}) {
    CoarseGrainedFields::Options o;
    o.kernel = kernel;
    o.width = kernel == Kernel::gaussian ? 1.0 : 2.5;
    CoarseGrainedFields fields(0.1, o);
    for (unsigned seed : {1u, 2u, 3u}) fields.add(test::random_frame(400, seed, Box(20.0, 17.0, 3.7 * seed), 700, seed));
    fields.finish();
    EXPECT_LT(fields.maps().integral_error, 1e-12) << kernel_name(kernel);
    EXPECT_GT(fields.maps().integral_error, 0.0);  // it is measured, not assumed
  }
}

// A lattice of spacing 1 and radius 0.45: ν = π 0.45², σ_xx = f/a from the contacts, no shear
// or normal stress across, no kinetic stress (the grains ride the mean flow).
TEST(Fields, ALatticeGivesItsOwnDensityAndStress) {
  const double a = 1.0, r = 0.45, f = 0.7, rate = 0.1;
  CoarseGrainedFields::Options o;
  o.width = 1.0;
  CoarseGrainedFields fields(rate, o);
  fields.add(lattice(24, 20, a, r, f, rate));
  fields.finish();
  const auto& m = fields.maps();
  const double nu = std::numbers::pi * r * r;
  EXPECT_LT(spread(m.solid_fraction, nu), 0.01 * nu);
  EXPECT_LT(spread(m.contact_stress[0], f / a), 0.01 * f / a);
  for (int q : {1, 2, 3}) EXPECT_LT(spread(m.contact_stress[q], 0.0), 1e-12);
  for (int q = 0; q < 4; ++q) EXPECT_LT(spread(m.kinetic_stress[q], 0.0), 1e-12);
  // The velocity map is the mean flow in every row, the rows within the kernel's reach of the
  // sheared top and bottom too: an image across them moves with v ± (dδ/dt, 0).
  for (std::size_t b = 0; b < m.ny; ++b) {
    const double y = (b + 0.5) * m.height / m.ny;
    EXPECT_NEAR(m.velocity_x[b * m.nx + 3], rate * (y - 0.5 * m.height), 0.02 * rate * m.height) << y;
  }
}

// A grain just below the top of a cell sheared by δ: its images across the top lie at x − δ in
// the bottom rows (Lees-Edwards), which the map's bottom rows show.
TEST(Fields, KernelsCrossTheTopShiftedByTheOffset) {
  Frame one = lattice(1, 1, 1.0, 0.5, 0.0, 0.1);
  one.contacts.clear();
  one.box = Box(20.0, 20.0, 7.0);
  one.position[0] = {3.0, 19.8};
  one.velocity[0] = {0.0, 0.0};
  CoarseGrainedFields::Options o;
  o.width = 1.0;
  o.spacing = 0.25;
  CoarseGrainedFields fields(0.1, o);
  fields.add(one);
  fields.finish();
  const auto& m = fields.maps();
  double weight = 0, sx = 0, sy = 0;
  for (std::size_t b = 0; b < m.ny; ++b) {
    const double y = (b + 0.5) * 20.0 / m.ny;
    if (y > 5) continue;
    for (std::size_t a = 0; a < m.nx; ++a) {
      const double w = m.density[b * m.nx + a], x = (a + 0.5) * 20.0 / m.nx;
      // x around 3 − 7 = −4, i.e. 16 in the cell.
      weight += w;
      sx += w * x;
      sy += w * y;
    }
  }
  EXPECT_NEAR(sx / weight, 16.0, 0.05);
  EXPECT_GT(weight * 0.0625, 0.2);  // a good part of the grain's mass lies across the top
}

TEST(Fields, BadOptionsAndCellsTooSmallAreRefused) {
  CoarseGrainedFields::Options o;
  o.width = -1;
  EXPECT_THROW(CoarseGrainedFields(0.1, o), UsageError);
  o.width = 1;
  EXPECT_THROW(CoarseGrainedFields(0.0, o), UsageError);
  EXPECT_THROW(parse_kernel("box"), UsageError);
  o.width = 5;  // reaches 15 d, beyond half of a 20 d cell
  CoarseGrainedFields wide(0.1, o);
  EXPECT_THROW(wide.add(test::random_frame(100, 1, Box(20.0, 20.0, 0.0), 10, 1)), InputError);
  CoarseGrainedFields none(0.1, CoarseGrainedFields::Options{});
  EXPECT_THROW(none.finish(), InputError);
  CoarseGrainedFields::Options coarse;
  coarse.spacing = 2.0;
  EXPECT_TRUE(CoarseGrainedFields(0.1, coarse).too_coarse());
}
