// gs-analyze motion's analysis (analyze/analyses/motion.hpp, docs/motion.md): the affine part
// removed exactly, a known diffusion coefficient recovered, D²min against a brute-force
// reference, image counts reconstructed as they were, and the runs too sparse refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "error.hpp"
#include "fixtures.hpp"
#include "motion.hpp"

using namespace gs;
using namespace gs::analyze;

namespace {

/// Random walkers in a sheared cell of fixed height: frames every `interval` of strain, each
/// grain moved by the cell's affine map (u_x = γ̇ (y − H/2)) and a Gaussian step of variance
/// 2 D interval per axis, then wrapped, with its image counts from the wrap.
std::vector<Frame> walkers(std::size_t n, std::size_t frames, double interval, double diffusion, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, std::sqrt(2.0 * diffusion * interval));
  const double L = 40.0, H = 32.0;
  Frame f = test::random_frame(n, 0, Box(L, H, 0.3), 0, seed);
  std::vector<Vec2> unwrapped = f.position;
  double offset = 0.3;  // δ_u
  std::vector<Frame> out;
  for (std::size_t t = 0; t < frames; ++t) {
    if (t > 0) {
      const double change = H * interval;
      for (Vec2& r : unwrapped) r = {r.x + (r.y / H - 0.5) * change + step(rng), r.y + step(rng)};
      offset += change;
    }
    f.step = static_cast<std::int64_t>(t) * 100;
    f.time = interval * static_cast<double>(t);
    f.strain = f.time;
    f.box = Box(L, H, offset);
    f.image.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      Vec2 r = unwrapped[k];
      const Crossings c = f.box.wrap(r);
      f.position[k] = r;
      f.image[k] = {c.x, c.y};
    }
    out.push_back(f);
  }
  return out;
}

UnwrappedFrames unwrap(const std::vector<Frame>& frames, bool strip_images = false) {
  UnwrappedFrames u;
  for (Frame f : frames) {
    if (strip_images) f.image.clear();
    u.add(f);
  }
  return u;
}

GrainMotion::Options options() {
  GrainMotion::Options o;
  o.max_lag = 3.0;
  o.fit_from = 0.5;
  o.fit_to = 3.0;
  return o;
}

}  // namespace

TEST(Motion, UnwrappedCentresAreTheWalkersOwn) {
  const auto frames = walkers(300, 40, 0.1, 0.02, 3);
  const UnwrappedFrames u = unwrap(frames);
  for (std::size_t f = 0; f < frames.size(); ++f)
    for (std::size_t k = 0; k < 300; ++k) {
      const Vec2 a = u.at(f, k), b = frames[f].unwrapped(k);
      EXPECT_NEAR(a.x, b.x, 1e-9);
      EXPECT_NEAR(a.y, b.y, 1e-9);
    }
  // δ_u grows by H Δγ a frame, across its wraps.
  EXPECT_NEAR(u.offset().back() - u.offset().front(), 32.0 * 0.1 * 39, 1e-9);
}

// MSD_y = 2 D Δγ for walkers of diffusion D (per unit strain): D recovered within its error;
// and the non-affine MSD_x is Taylor's shear dispersion, 2 D Δγ + (2/3) D Δγ³ for γ̇ = 1 (here
// its sum over the n steps of the lag, σ² Δγ² (n − 1) n (2n − 1)/6 with σ² = 2 D Δγ a step).
TEST(Motion, RecoversTheDiffusionOfRandomWalkers) {
  const double diffusion = 0.05;
  const UnwrappedFrames u = unwrap(walkers(1500, 200, 0.1, diffusion, 7));
  GrainMotion m(options());
  m.compute(u);
  const auto& s = m.summary();
  EXPECT_GT(s.diffusion_error, 0.0);
  EXPECT_LT(std::abs(s.diffusion - diffusion), 3.0 * s.diffusion_error + 1e-3) << s.diffusion << " +- " << s.diffusion_error;
  EXPECT_LT(s.diffusion_error, 0.05 * diffusion);
  for (std::size_t k = 1; k < s.lags.size(); ++k) {
    EXPECT_NEAR(s.msd_y[k], 2 * diffusion * s.lags[k], 0.05 * 2 * diffusion * s.lags[k] + 2e-4) << k;
    const double n = static_cast<double>(k), step2 = 2 * diffusion * 0.1;
    const double taylor = step2 * n + step2 * 0.01 * (n - 1) * n * (2 * n - 1) / 6;
    EXPECT_NEAR(s.msd_x[k], taylor, 0.05 * taylor + 2e-4) << k;
  }
}

// The affine part: a cell sheared and dilated with no grain moving relative to it leaves no
// displacement, no D²min, whatever δ does; without the affine part removed (none) the
// displacement is the shear's.
TEST(Motion, AnAffineDeformationLeavesNothing) {
  const auto frames = walkers(400, 40, 0.1, 0.0, 11);
  const UnwrappedFrames u = unwrap(frames);
  GrainMotion m(options());
  m.compute(u);
  const auto& s = m.summary();
  for (std::size_t k = 1; k < s.lags.size(); ++k) {
    EXPECT_LT(s.msd_y[k], 1e-20);
    EXPECT_LT(s.msd_x[k], 1e-20);
  }
  EXPECT_LT(s.d2min_p90, 1e-20);
  GrainMotion::Options raw = options();
  raw.flow = AffineFlow::none;
  GrainMotion r(raw);
  r.compute(u);
  // Raw x displacement (y/H − 1/2) H Δγ: its mean square over grains uniform in y is H² Δγ²/12.
  const auto& t = r.summary();
  EXPECT_NEAR(t.msd_x[10], 32.0 * 32.0 * 1.0 / 12.0, 0.1 * 32.0 * 32.0 / 12.0);
  EXPECT_LT(t.msd_y[10], 1e-20);
}

// D²min of every grain against a reference that knows no image counts: neighbours by trying
// every lattice image at the start, their separations at the end by the minimum image of the
// end frame, and X from the 4 × 4 normal equations solved by elimination.
TEST(Motion, D2minMatchesABruteForceReference) {
  const auto frames = walkers(600, 2, 0.1, 0.003, 5);
  const UnwrappedFrames u = unwrap(frames);
  GrainMotion::Options o = options();
  o.cutoff = 3.0;
  GrainMotion m(o);
  const auto got = m.residuals(u, 0, 1);
  const Frame &a = frames[0], &b = frames[1];
  int compared = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::vector<std::pair<Vec2, Vec2>> pairs;
    for (std::size_t j = 0; j < a.size(); ++j) {
      if (j == i) continue;
      a.box.for_each_image(2, 2, [&](ImageShift t) {
        const Vec2 d0 = a.box.image(a.position[j], t) - a.position[i];
        if (norm2(d0) < o.cutoff * o.cutoff) pairs.push_back({d0, b.box.minimum_image(b.position[j] - b.position[i])});
      });
    }
    ASSERT_EQ(pairs.size(), got[i].neighbours) << i;
    if (pairs.size() < 3) continue;
    // Unknowns (X_xx, X_xy, X_yx, X_yy): Σ |d1 − X d0|² is minimal where M x = v.
    double M[4][5] = {};
    for (const auto& [d0, d1] : pairs) {
      const double rows[2][4] = {{d0.x, d0.y, 0, 0}, {0, 0, d0.x, d0.y}};
      const double target[2] = {d1.x, d1.y};
      for (int r = 0; r < 2; ++r)
        for (int p = 0; p < 4; ++p) {
          for (int q = 0; q < 4; ++q) M[p][q] += rows[r][p] * rows[r][q];
          M[p][4] += rows[r][p] * target[r];
        }
    }
    for (int p = 0; p < 4; ++p)
      for (int q = p + 1; q < 4; ++q) {
        const double f = M[q][p] / M[p][p];
        for (int c = p; c < 5; ++c) M[q][c] -= f * M[p][c];
      }
    double x[4];
    for (int p = 3; p >= 0; --p) {
      double v = M[p][4];
      for (int q = p + 1; q < 4; ++q) v -= M[p][q] * x[q];
      x[p] = v / M[p][p];
    }
    double d2 = 0;
    for (const auto& [d0, d1] : pairs) {
      const Vec2 r{d1.x - x[0] * d0.x - x[1] * d0.y, d1.y - x[2] * d0.x - x[3] * d0.y};
      d2 += norm2(r);
    }
    EXPECT_NEAR(got[i].d2min, d2, 1e-9 * (1 + d2)) << i;
    ++compared;
  }
  EXPECT_GT(compared, 550);
}

// Frames without image counts: reconstructed from one frame to the next, the same motion.
TEST(Motion, ReconstructedImageCountsGiveTheSameMotion) {
  const auto frames = walkers(500, 60, 0.1, 0.02, 13);
  const UnwrappedFrames with = unwrap(frames), without = unwrap(frames, true);
  EXPECT_FALSE(with.reconstructed());
  EXPECT_TRUE(without.reconstructed());
  EXPECT_GT(without.largest_step(), 0.0);
  GrainMotion a(options()), b(options());
  a.compute(with);
  b.compute(without);
  EXPECT_NEAR(a.summary().diffusion, b.summary().diffusion, 1e-9);
  for (std::size_t k = 1; k < a.summary().lags.size(); ++k) EXPECT_NEAR(a.summary().msd_x[k], b.summary().msd_x[k], 1e-9);
  EXPECT_NEAR(a.summary().d2min_mean, b.summary().d2min_mean, 1e-9);
  // Steps of a quarter cell cannot be placed: refused, naming the grain.
  auto far = frames;
  far[5].position[3] = far[5].box.image(far[5].position[3], {0, 0});
  far[5].position[3].x = std::fmod(far[5].position[3].x + 15.0, 40.0);
  EXPECT_THROW(unwrap(far, true), InputError);
}

TEST(Motion, RunsTooSparseAndBadOptionsAreRefused) {
  const UnwrappedFrames u = unwrap(walkers(200, 20, 0.1, 0.02, 17));
  GrainMotion::Options o = options();
  o.window = 0.15;  // not a whole number of frame intervals
  EXPECT_THROW(GrainMotion(o).compute(u), InputError);
  GrainMotion::Options longer = options();
  longer.max_lag = longer.fit_to = 5.0;  // 1.9 of strain in the run
  EXPECT_THROW(GrainMotion(longer).compute(u), InputError);
  for (double bad : {-1.0, 0.0, double(NAN), double(INFINITY)}) {
    GrainMotion::Options p = options();
    p.cutoff = bad;
    EXPECT_THROW(GrainMotion{p}, UsageError) << bad;
  }
  GrainMotion::Options backwards = options();
  backwards.fit_from = 4.0;
  EXPECT_THROW(GrainMotion{backwards}, UsageError);
  EXPECT_THROW(parse_affine_flow("affine"), UsageError);
  // A frame of other grains.
  auto frames = walkers(200, 3, 0.1, 0.02, 19);
  frames[2].id[0] = 9999;
  EXPECT_THROW(unwrap(frames), InputError);
}
