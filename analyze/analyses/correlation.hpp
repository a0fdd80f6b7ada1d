// Autocorrelation F(R) of the local solid fraction field (Rognon et al., eq. 5), by FFT on a
// grid in the cell's fractional (sheared) coordinates, and a real-space reference estimator.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frame.hpp"
#include "statistics.hpp"
#include "tessellation.hpp"

namespace gs::analyze {

/// The field is sampled at the centres of an n_x × n_y grid in fractional coordinates s, so it
/// is exactly periodic under the Lees–Edwards lattice whatever δ is; a lag Δs maps to the
/// Cartesian R = Δs_x a + Δs_y b (minimum image through Box). n_x, n_y are fixed by the first
/// frame (L/spacing, H/spacing) and the FFTW plans are reused for every later frame.
class SolidFractionCorrelation {
 public:
  enum class Method { fft, direct };
  /// spacing: grid spacing in d; max_radius: largest R of the radial profile.
  SolidFractionCorrelation(double spacing, double max_radius, Method method = Method::fft);
  ~SolidFractionCorrelation();

  /// One frame's part of F(R): its radial sums and counts, overall and along x and y.
  struct Terms {
    std::vector<double> sum, count, sum_x, count_x, sum_y, count_y;
  };
  /// The terms of one frame; field(r) returns ν at a point r of the primary cell. The first
  /// call fixes the grid by its frame and must run alone; later calls may run at once on
  /// several threads (frame_pipeline.hpp).
  Terms terms(const Frame& frame, const std::function<double(Vec2)>& field);
  /// Accumulates one frame's terms (frames are averaged in the order they are added).
  void add(const Terms& terms);
  /// add(terms(frame, field)).
  void add(const Frame& frame, const std::function<double(Vec2)>& field) { add(terms(frame, field)); }

  std::size_t frames() const { return m_frames; }
  /// Radial bins (centres), frame-averaged F(R), with F(0) = 1.
  std::vector<double> radii() const;
  std::vector<double> values() const;
  /// Mean |F_x(R) − F_y(R)| over R ≤ 3 between lags within 22.5° of the x and y axes.
  double anisotropy() const;
  /// F(R) ≈ A exp(−R / L_c) over [fit_min, R where F < floor], the amplitude A free: F is
  /// not a pure exponential below a grain (F(0) = 1 is the field's own variance, and the cells'
  /// structure bends it there), so a fit held to A = 1 would let those first points set L_c.
  /// On 200 frames of 16000 grains at I = 0.1, η = 0: A = 1.13, L_c = 0.61 d.
  ExponentialFit fit(double fit_min, double floor = 0.05) const;

 private:
  struct Plans;
  double m_spacing, m_max_radius;
  Method m_method;
  std::unique_ptr<Plans> m_plans;
  std::size_t m_nx = 0, m_ny = 0, m_frames = 0;
  std::vector<double> m_sum, m_count, m_sum_x, m_count_x, m_sum_y, m_count_y;
};

/// The grain-pair estimator, free of any grid: F(R) = ⟨δν_i δν_j⟩ over pairs of grains whose
/// centres are R apart (minimum image), divided by ⟨δν_i²⟩, per frame, then frame-averaged.
/// δν_i = ν_i − the frame's mean over grains. F(0) = 1 is the self term; pairs start at the
/// contact distance, so F(R) shows the peak at R ≈ d the paper describes before its decay.
/// Lags are kept below half the smaller cell side, where the minimum image is unique.
class GrainCorrelation {
 public:
  /// bin: width of the distance bins in d; max_radius: largest R.
  GrainCorrelation(double bin, double max_radius);

  /// One frame's part: per distance bin, the sum of δν_i δν_j / ⟨δν²⟩ and the pair count.
  struct Terms {
    std::vector<double> sum, count;
    bool used = false;  ///< false for a uniform field (nothing to correlate: not counted)
  };
  /// The terms of one frame with its per-grain ν_i (the size of the frame); pairs are found on
  /// a grid of cells at least the largest R wide, so the cost is linear in N. Thread-safe.
  Terms terms(const Frame& frame, const std::vector<double>& nu) const;
  void add(const Terms& terms);
  void add(const Frame& frame, const std::vector<double>& nu) { add(terms(frame, nu)); }

  std::size_t frames() const { return m_frames; }
  /// 0 (the self term), then the centres of the bins that received pairs.
  std::vector<double> radii() const;
  std::vector<double> values() const;
  /// F(R) ≈ A exp(−R / L_c) over [fit_min, R where F < floor], amplitude free (the peak at d
  /// sits above the self term's line).
  ExponentialFit fit(double fit_min, double floor = 0.05) const;

 private:
  double m_bin, m_max_radius;
  std::size_t m_frames = 0;
  std::vector<double> m_sum, m_count;
};

/// F(R) of a run's local solid fraction by one of the three estimators (`gs-analyze
/// correlate`): on the grid by FFT or by the direct sum (SolidFractionCorrelation), or over
/// grain pairs (GrainCorrelation). A frame's ν_i are its own when an upstream tessellation left
/// them in the frame, else its radical tessellation's (which the grid methods also use to
/// sample the field).
class LocalSolidFractionCorrelation {
 public:
  enum class Method { fft, direct, grains };
  /// "fft", "direct" or "grains"; throws UsageError otherwise.
  static Method parse_method(const std::string& name);
  static const char* method_name(Method method);
  /// The spacing a method takes by default: d/4 for the grid (docs/accuracy.md, "Correlation",
  /// grid spacing), d/10 for the grain pairs' distance bins.
  static double default_spacing(Method method) { return method == Method::grains ? 0.1 : 0.25; }
  /// spacing: the grid spacing (fft, direct) or the distance bin (grains), d. Throws
  /// UsageError as the estimators do.
  LocalSolidFractionCorrelation(Method method, double spacing, double max_radius);

  struct Terms {
    std::optional<GrainCorrelation::Terms> grains;
    std::optional<SolidFractionCorrelation::Terms> grid;
  };
  /// One frame's terms; `tessellate` gives its tessellation and is called only when needed.
  /// As SolidFractionCorrelation::terms, the first call must run alone.
  Terms terms(const Frame& frame, const std::function<const RadicalTessellation&()>& tessellate);
  /// Accumulates one frame's terms, the frame at `strain` (frames in order).
  void add(const Terms& terms, double strain);
  std::size_t frames() const;

  struct Summary {
    Method method = Method::fft;
    std::size_t frames = 0;
    double spacing = 0.0, from_strain = NAN, to_strain = NAN;
    std::vector<double> radii, values;
    double anisotropy = NAN;  ///< of the grid methods (NaN for grains)
    ExponentialFit fit;
  };
  /// The frame-averaged F(R) and its fit from fit_min (< 0: one grid spacing; grains: 1 d,
  /// past the contact peak); InputError when no frame was added.
  Summary summary(double fit_min = -1.0) const;

 private:
  Method m_method;
  double m_spacing;
  std::optional<SolidFractionCorrelation> m_field;
  std::optional<GrainCorrelation> m_pairs;
  double m_first_strain = NAN, m_last_strain = NAN;
};

}  // namespace gs::analyze
