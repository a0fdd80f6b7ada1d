// Statistics shared by the analyses: steady-state detection, block-average errors, fits.
#pragma once

#include <string>
#include <vector>

namespace gs::analyze {

/// Mean and its standard error from blocking (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461,
/// 1989): the series is halved repeatedly and the largest error estimate over the levels with
/// at least 8 blocks is kept, which bounds the effect of correlations between samples.
///
/// `plateau` says whether the blocking reached its plateau, by Lee, Drummond & Needs's criterion
/// (Phys. Rev. B 83, 245113, 2011): some level of blocks of B samples, at least 8 of them, has
/// B³ > 2 N (σ_B/σ_1)⁴, σ_B the error estimate at that level and σ_1 the naive one. Without it
/// the series is correlated over a good part of its length: the error is a lower bound, and two
/// runs (seeds) can differ by several of them; a longer run or more runs give the error.
struct Estimate {
  double mean = 0.0;
  double error = 0.0;
  std::size_t samples = 0;
  bool plateau = true;
};
Estimate block_average(const std::vector<double>& series);

/// How many leading samples of `x` are evenly spaced: each step within `tolerance` (relative)
/// of the first; 2 at least when x has 2 (a run's last frame, written at its final step, often
/// falls off the grid).
std::size_t evenly_spaced_prefix(const std::vector<double>& x, double tolerance);

/// First index of the steady state by the marginal standard error rule (MSER, White 1997):
/// the truncation that minimises the standard error of the remaining mean, searched over the
/// first half of the series.
std::size_t steady_state_start(const std::vector<double>& series);

/// Fit of y ≈ A exp(−x / scale) by least squares on ln y, over the points with x in
/// [x_min, x_max] and y > floor. With fixed_amplitude the fit is through A = 1.
struct ExponentialFit {
  double scale = 0.0;      ///< L_c or D_p
  double scale_error = 0.0;
  double amplitude = 1.0;
  double x_min = 0.0, x_max = 0.0;
  std::size_t points = 0;
  double residual = 0.0;   ///< RMS of ln y − model
  bool holds = false;
  std::string verdict;     ///< "exponential" or the reason the fit is rejected
};
ExponentialFit fit_exponential(const std::vector<double>& x, const std::vector<double>& y,
                               double x_min, double x_max, double floor, bool fixed_amplitude,
                               double max_residual = 0.15);

/// Weighted straight line y = a + b x with standard errors and reduced χ².
struct LineFit {
  double intercept = 0.0, intercept_error = 0.0;
  double slope = 0.0, slope_error = 0.0;
  double reduced_chi2 = 0.0;
  std::size_t points = 0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& sigma);

}  // namespace gs::analyze
