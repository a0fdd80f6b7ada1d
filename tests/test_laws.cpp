// The headline numbers on series with a known answer: the steady-state rheology of one run
// (steady_rheology), the constitutive laws across runs (fit_laws) and the collapse of contact
// persistence curves (collapse_difference).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "error.hpp"
#include "laws.hpp"
#include "persistence.hpp"
#include "rheology.hpp"

using namespace gs;
using namespace gs::analyze;

namespace {

/// A run's observables: a transient of `transient` samples in which ν rises from 0.5 and σ_yy
/// relaxes from 3, then a steady state at ν, σ_yy = pressure and S = μ σ_yy, each with
/// independent Gaussian noise of relative size `noise`; one sample per strain 0.05.
std::vector<Observables> series(std::size_t samples, std::size_t transient, double nu, double pressure,
                                double mu, double noise, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Observables> out(samples);
  for (std::size_t k = 0; k < samples; ++k) {
    const double ramp = k < transient ? 1.0 - double(k) / double(transient) : 0.0;
    Observables& o = out[k];
    o.step = static_cast<std::int64_t>(100 * k);
    o.strain = 0.05 * double(k);
    o.time = o.strain / 0.1;
    o.solid_fraction = nu - (nu - 0.5) * ramp + noise * nu * gauss(rng);
    o.pressure = pressure + (3.0 - pressure) * ramp + noise * pressure * gauss(rng);
    o.stress[3] = o.pressure;
    o.stress[1] = o.stress[2] = -(mu * o.pressure + noise * gauss(rng));
    o.coordination = 3.5 + 0.1 * gauss(rng);
  }
  return out;
}

Rheology point(double inertial_number, double eta, double nu, double mu, double error,
               std::string state = "homogeneous") {
  Rheology r;
  r.source = "I" + std::to_string(inertial_number);
  r.inertial_number = r.measured_inertial_number = inertial_number;
  r.cohesion_number = eta;
  r.solid_fraction = {nu, error};
  r.friction = {mu, error};
  r.steady = true;
  r.verdict = "steady";
  r.flow_state = std::move(state);
  r.flow_verdict = r.flow_state;
  return r;
}

}  // namespace

TEST(SteadyRheology, RecoversTheSteadyMeansWithinTheirErrorBars) {
  const auto o = series(800, 100, 0.80, 1.0, 0.3, 0.01);
  const Rheology r = steady_rheology(o, 0.1, 2.0);
  EXPECT_TRUE(r.steady) << r.verdict;
  EXPECT_TRUE(r.law_point());
  // The steady state starts after the transient, and not long after.
  EXPECT_GE(r.steady_strain, o[100].strain * 0.9);
  EXPECT_LE(r.steady_strain, o[200].strain);
  // Independent noise: the error bar is the standard error, sigma / sqrt(n), within a factor 2.
  const double n = double(r.steady_samples);
  EXPECT_NEAR(r.solid_fraction.error, 0.008 / std::sqrt(n), 0.004 / std::sqrt(n));
  EXPECT_LT(std::abs(r.solid_fraction.mean - 0.80), 4.0 * r.solid_fraction.error);
  EXPECT_LT(std::abs(r.pressure.mean - 1.0), 4.0 * r.pressure.error);
  EXPECT_LT(std::abs(r.friction.mean - 0.3), 4.0 * r.friction.error);
  EXPECT_GT(r.friction.error, 0.0);
  // I measured at the pressure reached: I sqrt(P / <sigma_yy>).
  EXPECT_DOUBLE_EQ(r.measured_inertial_number, 0.1 / std::sqrt(r.pressure.mean));
  EXPECT_EQ(r.cohesion_number, 2.0);
}

TEST(SteadyRheology, MuStarIsTheRatioOfMeansNotTheMeanOfRatios) {
  // S = 0.3 while P alternates between 0.5 and 1.5: <S>/<P> = 0.3, whereas the mean of S/P
  // would be (0.6 + 0.2) / 2 = 0.4.
  auto o = series(400, 0, 0.8, 1.0, 0.3, 0.0);
  for (std::size_t k = 0; k < o.size(); ++k) {
    o[k].pressure = o[k].stress[3] = k % 2 ? 1.5 : 0.5;
    o[k].stress[1] = -0.3;
  }
  const Rheology r = steady_rheology(o, 0.1, 0.0);
  EXPECT_NEAR(r.friction.mean, 0.3, 1e-12);
}

TEST(SteadyRheology, ShortOrUncontrolledRunsAreNotSteady) {
  EXPECT_THROW(steady_rheology(series(15, 0, 0.8, 1.0, 0.3, 0.01), 0.1, 0.0), InputError);
  const Rheology brief = steady_rheology(series(40, 0, 0.8, 1.0, 0.3, 0.01), 0.1, 0.0);
  EXPECT_FALSE(brief.steady);
  EXPECT_NE(brief.verdict.find("not steady"), std::string::npos) << brief.verdict;
  const Rheology loose = steady_rheology(series(800, 100, 0.8, 1.2, 0.3, 0.01), 0.1, 0.0);
  EXPECT_FALSE(loose.steady);
  EXPECT_NE(loose.verdict.find("pressure not controlled"), std::string::npos) << loose.verdict;
  EXPECT_FALSE(loose.law_point());
}

TEST(ConstitutiveLaws, ALinearSeriesGivesItsInterceptAndSlope) {
  // ν = 0.82 − 0.3 I and μ* = 0.25 + 0.9 I exactly, at five I, in two η groups.
  std::vector<Rheology> runs;
  for (double I : {0.02, 0.05, 0.1, 0.2, 0.3}) {
    runs.push_back(point(I, 0.0, 0.82 - 0.3 * I, 0.25 + 0.9 * I, 1e-3));
    runs.push_back(point(I, 10.0, 0.78 - 0.5 * I, 0.55 + 0.7 * I, 1e-3));
  }
  const auto fits = fit_laws(runs);
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[0].cohesion_number, 0.0);
  EXPECT_EQ(fits[0].points, 5u);
  EXPECT_NEAR(fits[0].dilatancy.intercept, 0.82, 1e-12);
  EXPECT_NEAR(-fits[0].dilatancy.slope, 0.3, 1e-12);
  EXPECT_NEAR(fits[0].friction.intercept, 0.25, 1e-12);
  EXPECT_NEAR(fits[0].friction.slope, 0.9, 1e-12);
  EXPECT_NEAR(fits[0].dilatancy.reduced_chi2, 0.0, 1e-12);
  EXPECT_EQ(fits[0].dilatancy_verdict, "linear law holds");
  EXPECT_NEAR(fits[1].friction.intercept, 0.55, 1e-12);
  EXPECT_NEAR(-fits[1].dilatancy.slope, 0.5, 1e-12);
  // Equal error bars: the intercept's error of an unweighted line fit.
  double sx = 0, sxx = 0;
  for (double I : {0.02, 0.05, 0.1, 0.2, 0.3}) { sx += I; sxx += I * I; }
  EXPECT_NEAR(fits[0].dilatancy.intercept_error, 1e-3 * std::sqrt(sxx / (5 * sxx - sx * sx)), 1e-12);
}

TEST(ConstitutiveLaws, OnlySteadyHomogeneousRunsAreFittedAndTheOthersAreListed) {
  std::vector<Rheology> runs;
  for (double I : {0.02, 0.05, 0.1}) runs.push_back(point(I, 1.0, 0.82 - 0.3 * I, 0.3 + I, 1e-3));
  runs.push_back(point(0.2, 1.0, 0.6, 2.0, 1e-3, "localised"));
  Rheology unsteady = point(0.3, 1.0, 0.5, 3.0, 1e-3);
  unsteady.steady = false;
  unsteady.verdict = "not steady: run longer";
  runs.push_back(unsteady);
  const auto fits = fit_laws(runs);
  ASSERT_EQ(fits.size(), 1u);
  EXPECT_EQ(fits[0].runs, 5u);
  EXPECT_EQ(fits[0].points, 3u);
  EXPECT_NEAR(fits[0].dilatancy.intercept, 0.82, 1e-12);  // the outliers did not enter
  EXPECT_NE(fits[0].excluded.find("localised"), std::string::npos) << fits[0].excluded;
  EXPECT_NE(fits[0].excluded.find("not steady"), std::string::npos) << fits[0].excluded;
}

TEST(ConstitutiveLaws, TooFewRunsAreRejectedAndACurvedSeriesFails) {
  const auto two = fit_laws({point(0.05, 0.0, 0.8, 0.3, 1e-3), point(0.1, 0.0, 0.79, 0.32, 1e-3)});
  EXPECT_NE(two[0].dilatancy_verdict.find("fit rejected"), std::string::npos);
  std::vector<Rheology> curved;
  for (double I : {0.02, 0.05, 0.1, 0.2, 0.3}) curved.push_back(point(I, 0.0, 0.82 - 2.0 * I * I, 0.3, 1e-3));
  const auto fits = fit_laws(curved);
  EXPECT_GT(fits[0].dilatancy.reduced_chi2, 100.0);
  EXPECT_NE(fits[0].dilatancy_verdict.find("law fails"), std::string::npos);
  EXPECT_EQ(fits[0].friction_verdict, "linear law holds");
}

namespace {

/// Frames in which contact (k, k+1) is active in frames k − window + 1 .. k: each frame holds
/// `window` consecutive contacts, so P(T) = max(0, 1 − T / window) exactly, at D = spacing T.
ContactPersistence sliding(std::size_t frames, std::size_t window, double spacing) {
  ContactPersistence p;
  const std::size_t n = frames + window + 1;
  for (std::size_t f = 0; f < frames; ++f) {
    Frame frame;
    frame.strain = spacing * double(f);
    frame.time = frame.strain / 0.1;
    frame.position.assign(n, Vec2{});
    frame.id.resize(n);
    for (std::size_t k = 0; k < n; ++k) frame.id[k] = static_cast<std::int64_t>(k);
    for (std::size_t k = f; k < f + window; ++k)
      frame.contacts.push_back(static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k + 1), 1.0, 0.0, 0.01);
    p.add(frame);
  }
  p.compute();
  return p;
}

}  // namespace

TEST(PersistenceCollapse, CurvesOfOneLawInStrainCollapseAndOthersDoNot) {
  // P(D) = 1 − D in both runs: ten contacts per frame at spacing 0.1, five at spacing 0.2.
  const auto a = sliding(40, 10, 0.1), b = sliding(40, 5, 0.2);
  ASSERT_NEAR(a.values()[3], 0.7, 1e-12);
  ASSERT_NEAR(b.values()[2], 0.6, 1e-12);
  EXPECT_LT(collapse_difference(a, b), 1e-12);
  // P(D) = 1 − D/2: the largest gap to 1 − D (down to 0 at D = 1) is 1/2, at D = 1.
  const auto c = sliding(40, 20, 0.1);
  EXPECT_NEAR(collapse_difference(a, c), 0.5, 1e-12);
}
