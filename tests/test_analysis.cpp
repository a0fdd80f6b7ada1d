#include <fftw3.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "correlation.hpp"
#include "error.hpp"
#include "fixtures.hpp"
#include "persistence.hpp"
#include "statistics.hpp"
#include "tessellation.hpp"

using namespace gs;
using namespace gs::analyze;

TEST(Statistics, BlockAverageOfIndependentSamplesGivesTheStandardError) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(2.0, 0.5);
  std::vector<double> x(4096);
  for (auto& v : x) v = g(rng);
  const auto e = block_average(x);
  EXPECT_NEAR(e.mean, 2.0, 4 * 0.5 / 64);
  EXPECT_NEAR(e.error, 0.5 / 64, 0.3 * 0.5 / 64);
}

TEST(Statistics, BlockAverageWidensTheErrorOfCorrelatedSamples) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(8192);
  double v = 0.0;
  for (auto& s : x) s = v = 0.95 * v + g(rng);  // AR(1): error larger by sqrt((1+φ)/(1−φ)) ≈ 6.2
  const double naive = std::sqrt((1.0 / (1.0 - 0.95 * 0.95)) / 8192.0);
  EXPECT_GT(block_average(x).error, 3.5 * naive);
}

TEST(Statistics, SteadyStateStartSkipsTheTransient) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.01);
  std::vector<double> x(2000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = 0.8 - 0.4 * std::exp(-double(k) / 60.0) + g(rng);
  const std::size_t start = steady_state_start(x);
  EXPECT_GT(start, 150u);
  EXPECT_LT(start, 600u);
}

TEST(Statistics, ExponentialFitRecoversItsScaleAndRejectsOtherShapes) {
  std::vector<double> x, exponential, gaussian, flat;
  for (int k = 0; k < 60; ++k) {
    x.push_back(0.1 * k);
    exponential.push_back(std::exp(-0.1 * k / 0.7));
    gaussian.push_back(std::exp(-std::pow(0.1 * k, 2)));
    flat.push_back(1.0);
  }
  const auto good = fit_exponential(x, exponential, 0.0, 10.0, 0.01, true);
  EXPECT_TRUE(good.holds) << good.verdict;
  EXPECT_NEAR(good.scale, 0.7, 1e-9);
  const auto bent = fit_exponential(x, gaussian, 0.0, 10.0, 0.01, true);
  EXPECT_FALSE(bent.holds);
  EXPECT_NE(bent.verdict.find("rejected"), std::string::npos) << bent.verdict;
  EXPECT_FALSE(fit_exponential(x, flat, 0.0, 10.0, 0.01, true).holds);
}

namespace {

/// Frames whose contacts live an exponential strain lifetime of mean d_p (memoryless, so
/// P(D) = exp(−D / d_p) exactly in expectation), about `population` at a time.
std::vector<Frame> exponential_contacts(double d_p, double spacing, int frames, int population,
                                        unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double survive = std::exp(-spacing / d_p);
  const int grains = 4000;
  Frame base = test::random_frame(static_cast<std::size_t>(grains), 0, Box(100.0, 100.0, 0.0), 0, 1);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> active;
  std::vector<Frame> out;
  for (int t = 0; t < frames; ++t) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> next;
    for (const auto& c : active)
      if (u(rng) < survive) next.push_back(c);
    while (static_cast<int>(next.size()) < population) {
      auto a = static_cast<std::uint32_t>(u(rng) * (grains - 1));
      next.emplace_back(a, a + 1 + static_cast<std::uint32_t>(u(rng) * (grains - 1 - a)));
    }
    active = next;
    Frame f = base;
    f.step = t;
    f.strain = spacing * t;
    f.time = 10.0 * spacing * t;
    for (const auto& [i, j] : active) f.contacts.push_back(i, j, 1.0, 0.0, 1e-3);
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

TEST(Persistence, ExponentialLifetimesGiveTheirPersistenceStrain) {
  ContactPersistence p(150);
  for (const auto& f : exponential_contacts(0.5, 0.02, 600, 3000, 4)) p.add(f);
  p.compute();
  EXPECT_DOUBLE_EQ(p.values()[0], 1.0);
  const auto fit = p.fit();
  ASSERT_TRUE(fit.holds) << fit.verdict;
  EXPECT_NEAR(fit.scale, 0.5, 0.02 * 0.5);
  EXPECT_NEAR(p.strain_lags()[10], 0.2, 1e-12);
}

TEST(Persistence, AContactThatBreaksAndReformsCountsAsActive) {
  Frame f = test::random_frame(10, 0, Box(10.0, 10.0, 0.0), 0, 1);
  ContactPersistence p(2);
  for (int t = 0; t < 3; ++t) {
    Frame g = f;
    g.strain = 0.1 * t;
    g.time = 1.0 * t;
    if (t != 1) g.contacts.push_back(2, 3, 1.0, 0.0, 1e-3);  // broken at frame 1 only
    g.contacts.push_back(5, 6, 1.0, 0.0, 1e-3);
    p.add(g);
  }
  p.compute();
  EXPECT_DOUBLE_EQ(p.values()[2], 1.0);        // both contacts of frame 0 are active at frame 2
  EXPECT_DOUBLE_EQ(p.values()[1], 2.0 / 3.0);  // (1 + 1) of the (2 + 1) contacts at origins 0, 1
}

// An engine whose cell height breathes at a fixed tilt rate (LAMMPS's fix deform) writes
// frames evenly in time and by a few 1e-3 unevenly in strain: every frame is used, and a lag's
// strain is the mean spacing; a frame off the time grid is left out.
TEST(Persistence, FramesEvenInTimeAreUsedWhenTheirStrainsBreathe) {
  const Frame f = test::random_frame(10, 0, Box(10.0, 10.0, 0.0), 0, 1);
  const double strains[] = {0.0, 0.1003, 0.1998, 0.3004, 0.4, 0.47};
  const double times[] = {0.0, 1.0, 2.0, 3.0, 4.0, 4.7};
  ContactPersistence p(3);
  for (int t = 0; t < 6; ++t) {
    Frame g = f;
    g.strain = strains[t];
    g.time = times[t];
    g.contacts.push_back(5, 6, 1.0, 0.0, 1e-3);
    p.add(g);
  }
  p.compute();
  EXPECT_EQ(p.dropped_frames(), 1u);
  EXPECT_DOUBLE_EQ(p.strain_lags()[1], 0.1);
  EXPECT_DOUBLE_EQ(p.time_lags()[3], 3.0);
}

TEST(Persistence, NoContactsIsAnError) {
  ContactPersistence p;
  for (int t = 0; t < 3; ++t) {
    Frame g = test::random_frame(10, t, Box(10.0, 10.0, 0.0), 0, 1);
    p.add(g);
  }
  EXPECT_THROW(p.compute(), InputError);
}

namespace {

/// A Gaussian random field on an n × n grid of spacing h with covariance exp(−R / L), by
/// spectral synthesis: the 2D exponential covariance has the spectrum ∝ (1 + k² L²)^(−3/2).
std::vector<double> exponential_field(std::size_t n, double h, double length, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::size_t half = n / 2 + 1;
  std::vector<double> real(n * n);
  fftw_complex* spectrum = fftw_alloc_complex(n * half);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < half; ++i) {
      const double kx = 2 * std::numbers::pi * double(i) / (double(n) * h);
      const double ky = 2 * std::numbers::pi * (j <= n / 2 ? double(j) : double(j) - double(n)) / (double(n) * h);
      const double amplitude = std::sqrt(std::pow(1.0 + (kx * kx + ky * ky) * length * length, -1.5));
      spectrum[j * half + i][0] = amplitude * g(rng);
      spectrum[j * half + i][1] = amplitude * g(rng);
    }
  spectrum[0][0] = spectrum[0][1] = 0.0;
  fftw_plan plan = fftw_plan_dft_c2r_2d(int(n), int(n), spectrum, real.data(), FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  fftw_free(spectrum);
  return real;
}

}  // namespace

TEST(Correlation, SyntheticExponentialFieldGivesItsCorrelationLength) {
  const std::size_t n = 512;
  const double h = 0.25, length = 1.5;
  Frame f = test::random_frame(4, 0, Box(double(n) * h, double(n) * h, 0.0), 0, 1);
  SolidFractionCorrelation c(h, 8.0);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const auto field = exponential_field(n, h, length, seed);
    c.add(f, [&](Vec2 r) {
      const auto i = std::min(n - 1, static_cast<std::size_t>(r.x / h));
      const auto j = std::min(n - 1, static_cast<std::size_t>(r.y / h));
      return field[j * n + i];
    });
  }
  EXPECT_NEAR(c.values()[0], 1.0, 1e-12);
  const auto fit = c.fit(0.2, 0.05);
  ASSERT_TRUE(fit.holds) << fit.verdict;
  EXPECT_NEAR(fit.scale, length, 0.03 * length) << "range " << fit.x_min << " .. " << fit.x_max;
  EXPECT_LT(c.anisotropy(), 0.05);
}

namespace {

std::vector<double> correlation_of(const Frame& f, SolidFractionCorrelation::Method method) {
  RadicalTessellation t;
  t.compute(f);
  SolidFractionCorrelation c(0.25, 4.0, method);
  c.add(f, [&](Vec2 r) { return t.solid_fractions()[t.locate(r)]; });
  return c.values();
}

}  // namespace

TEST(Correlation, FftMatchesTheDirectSum) {
  const Frame f = test::deposit(150, Box(14.0, 13.0, 4.1), 0.5, 9);
  const auto fft = correlation_of(f, SolidFractionCorrelation::Method::fft);
  const auto direct = correlation_of(f, SolidFractionCorrelation::Method::direct);
  ASSERT_EQ(fft.size(), direct.size());
  for (std::size_t k = 0; k < fft.size(); ++k) EXPECT_NEAR(fft[k], direct[k], 1e-10) << k;
}

TEST(Correlation, EquivalentLeesEdwardsDescriptionsGiveTheSameCurve) {
  const Frame f = test::deposit(150, Box(14.0, 13.0, -5.3), 0.5, 10);
  // Translate by a whole number of grid cells in fractional coordinates and re-wrap: grains
  // that cross the top re-enter shifted by −δ, yet the field samples are only permuted.
  Frame moved = f;
  const double nx = std::lround(14.0 / 0.25), ny = std::lround(13.0 / 0.25);
  const Vec2 shift = f.box.from_fractional({7.0 / nx, 11.0 / ny});
  for (auto& r : moved.position) {
    r += shift;
    moved.box.wrap(r);
  }
  const auto a = correlation_of(f, SolidFractionCorrelation::Method::fft);
  const auto b = correlation_of(moved, SolidFractionCorrelation::Method::fft);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-9) << k;
}

TEST(Correlation, AFracturedSampleGetsARejectedFitNotALength) {
  // A dense slab filling the lower half of the cell and a void above it (the fractured samples
  // of the paper at eta >= 3): the field is a band pattern, F(R) is neither isotropic nor
  // exponential, and the fit must say so rather than report a length.
  const Frame slab = test::deposit(400, Box(32.0, 16.0, 0.0), 0.6, 17);
  Frame f = slab;
  f.box = Box(32.0, 32.0, 0.0);
  RadicalTessellation t;
  t.compute(f);
  SolidFractionCorrelation c(0.25, 12.0);
  c.add(f, [&](Vec2 r) { return t.solid_fractions()[t.locate(r)]; });
  const auto fit = c.fit(0.25, 0.05);
  EXPECT_FALSE(fit.holds) << "L_c = " << fit.scale << " over " << fit.x_min << " .. " << fit.x_max;
  EXPECT_NE(fit.verdict, "exponential");
  EXPECT_GT(c.anisotropy(), 0.05);  // isotropic flows: about 0.005
  RecordProperty("verdict", fit.verdict);
  RecordProperty("anisotropy", std::to_string(c.anisotropy()));
}

TEST(Correlation, GrainPairCellsFindEveryPairOfTheAllPairsSum) {
  // The cell grid (cells at least R_max wide, rows shifted by δ across the boundary) must
  // find exactly the pairs the minimum image puts within R_max: the same counts per bin as
  // trying every pair, and the same sums to round-off. Cells of 3, 4 and many per side.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const double offset : {0.0, 7.3, -11.9}) {
    const Frame f = test::deposit(1200, Box(44.0, 41.0, offset), 0.5, 29);
    std::vector<double> nu(f.size());
    for (double& v : nu) v = 0.6 + 0.3 * u(rng);
    for (const double reach : {2.5, 10.5, 14.0}) {
      const GrainCorrelation c(0.5, reach);
      const auto t = c.terms(f, nu);
      double mean = 0.0;
      for (double v : nu) mean += v;
      mean /= double(nu.size());
      double variance = 0.0;
      for (double v : nu) variance += (v - mean) * (v - mean);
      variance /= double(nu.size());
      std::vector<double> sum(t.sum.size(), 0.0), count(t.sum.size(), 0.0);
      for (std::size_t i = 0; i < f.size(); ++i)
        for (std::size_t j = i + 1; j < f.size(); ++j) {
          const double r = norm(f.box.minimum_image(f.position[j] - f.position[i]));
          const auto b = static_cast<std::size_t>(r / 0.5);
          if (r >= reach || b >= sum.size()) continue;
          sum[b] += (nu[i] - mean) * (nu[j] - mean);
          count[b] += 1.0;
        }
      for (std::size_t b = 0; b < sum.size(); ++b) {
        ASSERT_EQ(t.count[b], count[b]) << "offset " << offset << " reach " << reach << " bin " << b;
        if (count[b] > 0) {
          EXPECT_NEAR(t.sum[b], sum[b] / (count[b] * variance), 1e-12) << b;
        }
      }
    }
  }
}

TEST(Correlation, GrainPairEstimatorSeesSmoothFieldsAndIgnoresNoise) {
  const Frame f = test::deposit(900, Box(40.0, 38.0, 5.0), 0.5, 23);
  // A smooth field along x (wavelength L): neighbours carry nearly the same value, so F(R)
  // follows the radial average of cos(2πR_x/L), close to 1 at a grain diameter.
  std::vector<double> smooth(f.size()), noise(f.size());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.6, 0.9);
  for (std::size_t k = 0; k < f.size(); ++k) {
    smooth[k] = 0.75 + 0.1 * std::cos(2 * std::numbers::pi * f.position[k].x / 40.0);
    noise[k] = u(rng);
  }
  GrainCorrelation a(0.25, 6.0), b(0.25, 6.0);
  a.add(f, smooth);
  b.add(f, noise);
  const auto r = a.radii(), fa = a.values(), fb = b.values();
  ASSERT_EQ(fa.front(), 1.0);
  for (std::size_t k = 1; k < r.size(); ++k) {
    if (r[k] > 1.0 && r[k] < 2.0) {
      EXPECT_GT(fa[k], 0.9) << r[k];  // cos(2π 2/40) = 0.95
    }
    EXPECT_LT(std::abs(fb[k]), 0.1) << r[k];  // independent values: no correlation beyond noise
  }
  EXPECT_THROW(a.add(f, std::vector<double>(3, 0.7)), InputError);
  EXPECT_THROW(GrainCorrelation(0.0, 5.0), UsageError);
}

// block_average's error on a series correlated over many samples (an AR(1) process of
// correlation time 15 samples, τ_int = 29, 600 samples: about 20 independent ones, as a run's
// cluster sizes at η = 50): the mean lies within two error bars of the true mean in most of
// 400 series; below the nominal 95 %, as any error taken from one series this short is.
TEST(Statistics, BlockAverageCoversSeriesOfTwentyIndependentSamples) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double phi = std::exp(-1.0 / 15.0);
  int covered = 0;
  const int series = 400;
  for (int s = 0; s < series; ++s) {
    std::vector<double> x(600);
    double v = noise(rng) / std::sqrt(1 - phi * phi);
    for (double& e : x) {
      v = phi * v + noise(rng);
      e = v;
    }
    const Estimate b = gs::analyze::block_average(x);
    covered += std::abs(b.mean) < 2 * b.error;
  }
  const double rate = double(covered) / series;
  EXPECT_GT(rate, 0.85) << rate;
  EXPECT_LT(rate, 0.97) << rate;
}

// The plateau flag (Lee, Drummond & Needs): an AR(1) series with a correlation time of 2 samples
// over 4000 reaches it every time; one correlated over a sixth of its 600 samples (τ = 100) does
// not, and there the error bars are too small: fewer than 85 % of the means lie within two of
// them (about 65 % in a longer trial), where the nominal is 95 %.
TEST(Statistics, BlockingSaysWhenItsErrorHasNoPlateau) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto ar1 = [&](double tau, std::size_t n) {
    const double phi = std::exp(-1.0 / tau);
    std::vector<double> x(n);
    double v = noise(rng) / std::sqrt(1 - phi * phi);
    for (double& e : x) e = v = phi * v + noise(rng);
    return x;
  };
  int short_plateaus = 0, long_plateaus = 0, long_covered = 0;
  const int series = 60;
  for (int s = 0; s < series; ++s) {
    short_plateaus += gs::analyze::block_average(ar1(2.0, 4000)).plateau;
    const Estimate b = gs::analyze::block_average(ar1(100.0, 600));
    long_plateaus += b.plateau;
    long_covered += std::abs(b.mean) < 2 * b.error;
  }
  EXPECT_EQ(short_plateaus, series);
  EXPECT_LE(long_plateaus, series / 20);
  EXPECT_LT(double(long_covered) / series, 0.85);
  EXPECT_TRUE(gs::analyze::block_average(std::vector<double>(100, 3.0)).plateau);  // a constant needs none
}
