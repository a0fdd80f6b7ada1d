#include "statistics.hpp"

#include <cmath>
#include <limits>

#include "error.hpp"

namespace gs::analyze {

Estimate block_average(const std::vector<double>& series) {
  Estimate e;
  e.samples = series.size();
  if (series.empty()) return e;
  double sum = 0.0;
  for (double v : series) sum += v;
  e.mean = sum / double(series.size());
  std::vector<double> level = series;
  double best = 0.0, naive = 0.0, block = 1.0;
  bool plateau = false;
  const double n = double(series.size());
  while (level.size() >= 8) {
    double var = 0.0;
    for (double v : level) var += (v - e.mean) * (v - e.mean);
    var /= double(level.size() - 1);
    const double error = std::sqrt(var / double(level.size()));
    if (block == 1.0) naive = error;
    best = std::max(best, error);
    // Lee, Drummond & Needs: blocks of B samples are long enough when B³ > 2 N (σ_B/σ_1)⁴.
    const double ratio = naive > 0 ? error / naive : 0.0;
    if (block * block * block > 2.0 * n * ratio * ratio * ratio * ratio) plateau = true;
    std::vector<double> next(level.size() / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (level[2 * k] + level[2 * k + 1]);
    level = std::move(next);
    block *= 2.0;
  }
  e.error = best;
  e.plateau = plateau || naive == 0.0;
  return e;
}

std::size_t evenly_spaced_prefix(const std::vector<double>& x, double tolerance) {
  std::size_t n = std::min<std::size_t>(x.size(), 2);
  if (n < 2) return n;
  const double step = x[1] - x[0];
  while (n < x.size() && std::abs(x[n] - x[n - 1] - step) <= tolerance * step) ++n;
  return n;
}

std::size_t steady_state_start(const std::vector<double>& series) {
  const std::size_t n = series.size();
  if (n < 4) return 0;
  // Suffix sums give each truncation's mean and variance in O(1).
  std::vector<double> s1(n + 1, 0.0), s2(n + 1, 0.0);
  for (std::size_t k = n; k-- > 0;) {
    s1[k] = s1[k + 1] + series[k];
    s2[k] = s2[k + 1] + series[k] * series[k];
  }
  std::size_t best = 0;
  double best_value = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d <= n / 2; ++d) {
    const double m = double(n - d);
    const double mean = s1[d] / m;
    const double var = std::max(0.0, s2[d] / m - mean * mean);
    const double value = var / m;
    if (value < best_value) {
      best_value = value;
      best = d;
    }
  }
  return best;
}

ExponentialFit fit_exponential(const std::vector<double>& x, const std::vector<double>& y,
                               double x_min, double x_max, double floor, bool fixed_amplitude,
                               double max_residual) {
  ExponentialFit f;
  std::vector<double> xs, ls;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(x[k] >= x_min && x[k] <= x_max)) continue;
    if (!(y[k] > floor)) break;  // the curve has decayed into its noise
    xs.push_back(x[k]);
    ls.push_back(std::log(y[k]));
  }
  f.points = xs.size();
  if (xs.empty()) {
    f.verdict = "fit rejected: no point above the floor " + brief(floor) + " in the range";
    return f;
  }
  f.x_min = xs.front();
  f.x_max = xs.back();
  const std::size_t needed = fixed_amplitude ? 3 : 4;
  if (xs.size() < needed) {
    f.verdict = "fit rejected: only " + std::to_string(xs.size()) + " points in the range";
    return f;
  }
  double slope, intercept = 0.0, slope_var;
  const double n = double(xs.size());
  if (fixed_amplitude) {
    double sxx = 0, sxl = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) { sxx += xs[k] * xs[k]; sxl += xs[k] * ls[k]; }
    slope = sxl / sxx;
    double rss = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) rss += std::pow(ls[k] - slope * xs[k], 2);
    slope_var = rss / (n - 1) / sxx;
  } else {
    double sx = 0, sl = 0, sxx = 0, sxl = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      sx += xs[k]; sl += ls[k]; sxx += xs[k] * xs[k]; sxl += xs[k] * ls[k];
    }
    const double det = n * sxx - sx * sx;
    slope = (n * sxl - sx * sl) / det;
    intercept = (sl - slope * sx) / n;
    double rss = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) rss += std::pow(ls[k] - intercept - slope * xs[k], 2);
    slope_var = rss / (n - 2) * n / det;
  }
  double rss = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) rss += std::pow(ls[k] - intercept - slope * xs[k], 2);
  f.residual = std::sqrt(rss / n);
  f.amplitude = std::exp(intercept);
  if (!(slope < 0)) {
    f.verdict = "fit rejected: the curve does not decay (slope " + brief(slope) + ")";
    return f;
  }
  f.scale = -1.0 / slope;
  f.scale_error = std::sqrt(slope_var) / (slope * slope);
  // Curvature test: a straight ln y must not bend systematically. Compare the residuals of the
  // two halves; an exponential leaves them centred on zero.
  double first = 0, second = 0;
  const std::size_t half = xs.size() / 2;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const double r = ls[k] - intercept - slope * xs[k];
    (k < half ? first : second) += r;
  }
  first /= double(half);
  second /= double(xs.size() - half);
  if (f.residual > max_residual) {
    f.verdict = "fit rejected: RMS residual of ln y " + brief(f.residual) + " > " + brief(max_residual) +
                " (not exponential)";
    return f;
  }
  if (std::abs(first - second) > max_residual) {
    f.verdict = "fit rejected: ln y is curved (half-range residuals " + brief(first) + ", " +
                brief(second) + ")";
    return f;
  }
  f.holds = true;
  f.verdict = "exponential";
  return f;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& sigma) {
  LineFit f;
  f.points = x.size();
  double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double w = 1.0 / std::max(sigma[k] * sigma[k], 1e-300);
    s += w; sx += w * x[k]; sy += w * y[k]; sxx += w * x[k] * x[k]; sxy += w * x[k] * y[k];
  }
  const double det = s * sxx - sx * sx;
  if (x.size() < 2 || !(det > 0)) return f;
  f.slope = (s * sxy - sx * sy) / det;
  f.intercept = (sxx * sy - sx * sxy) / det;
  f.slope_error = std::sqrt(s / det);
  f.intercept_error = std::sqrt(sxx / det);
  double chi2 = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    chi2 += std::pow((y[k] - f.intercept - f.slope * x[k]) / sigma[k], 2);
  f.reduced_chi2 = x.size() > 2 ? chi2 / double(x.size() - 2) : 0.0;
  return f;
}

}  // namespace gs::analyze
