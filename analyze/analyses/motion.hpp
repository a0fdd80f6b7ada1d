// How grains move (docs/motion.md): displacements about the mean shear flow from the unwrapped
// centres (Frame::image), their mean-square displacement across (y) and along (x) the flow,
// the self-diffusion coefficient D_yy, and Falk & Langer's non-affine residual D²min with its
// distribution and spatial correlation.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "frame.hpp"
#include "statistics.hpp"

namespace gs::analyze {

/// The mean flow that displacements are measured about.
enum class AffineFlow {
  imposed,   ///< the cell's own: u_x = γ̇ (y − H/2) and the dilation y ∝ H, exactly from δ and H
  measured,  ///< the best straight line of each window's x displacements against y/H
  none,      ///< raw unwrapped displacements (what LAMMPS's compute msd gives)
};
AffineFlow parse_affine_flow(const std::string& name);  ///< throws UsageError
const char* affine_flow_name(AffineFlow flow);

/// Unwrapped centres of a sequence of frames, and the unwrapped Lees–Edwards offset δ_u
/// (the cell's ∫γ̇ H dt) that moves their image rows. Frames without image counts get counts
/// reconstructed from one frame to the next: the image of each grain whose displacement about
/// the mean flow is shortest, which is the true one while that displacement stays below a
/// quarter of the cell's smaller side (the largest one met is kept and reported).
class UnwrappedFrames {
 public:
  /// Frames in increasing strain, all with the first one's grains (by id); throws InputError
  /// (naming the step) otherwise, or when a reconstruction cannot be trusted.
  void add(const Frame& frame);

  std::size_t frames() const { return m_strain.size(); }
  std::size_t grains() const { return m_grains; }
  const std::vector<double>& strain() const { return m_strain; }
  /// δ_u of each frame (δ of the first frame plus the offset's unwrapped changes).
  const std::vector<double>& offset() const { return m_offset; }
  /// Unwrapped centre of grain k in frame f.
  Vec2 at(std::size_t f, std::size_t k) const { return m_position[f * m_grains + k]; }
  const std::vector<std::int64_t>& ids() const { return m_ids; }
  /// Whether the counts were reconstructed (the frames carried none), and the largest
  /// displacement about the mean flow between two frames met while doing it (d).
  bool reconstructed() const { return m_reconstructed; }
  double largest_step() const { return m_largest_step; }
  /// Frame f's cell.
  const Box& box(std::size_t f) const { return m_boxes[f]; }
  /// Frame f's centres wrapped into its cell (the unwrapped ones brought back).
  std::vector<Vec2> in_cell(std::size_t f) const;

 private:
  std::size_t m_grains = 0;
  std::vector<double> m_strain, m_offset;
  std::vector<Box> m_boxes;
  std::vector<Vec2> m_position;
  std::vector<std::int64_t> m_ids;
  bool m_reconstructed = false;
  double m_largest_step = 0.0;
};

/// The affine map of the cell between frames a and b of `frames` applied to a centre r of
/// frame a: y → y H_b/H_a, x → x + (y/H_a − 1/2)(δ_u(b) − δ_u(a)) (docs/motion.md).
Vec2 affine_image(const UnwrappedFrames& frames, std::size_t a, std::size_t b, Vec2 r);

/// Mean-square displacements and D_yy over time origins, and D²min over strain windows.
class GrainMotion {
 public:
  struct Options {
    AffineFlow flow = AffineFlow::imposed;
    double max_lag = 5.0;       ///< strain: the longest lag of the MSD
    double fit_from = 1.0;      ///< strain: the diffusive range of MSD_yy that gives D_yy
    double fit_to = 5.0;
    double origin_every = 0.0;  ///< strain between MSD time origins; 0: every frame
    double window = 0.1;        ///< strain window of D²min (a whole number of frame intervals)
    double cutoff = 2.5;        ///< D²min neighbours: centres closer than this (d)
    double reach = 10.0;        ///< D²min correlation: pairs closer than this (d)
    double bin = 0.25;          ///< its bin width (d)
  };
  /// Throws UsageError for options out of range (each named).
  explicit GrainMotion(Options options);

  /// Throws InputError when the frames are too few or too sparse for the options (the
  /// message names the frame interval and what it needed).
  void compute(const UnwrappedFrames& frames);

  /// D²min of one grain: Σ_j |d_ij(b) − X d_ij(a)|² minimised over the 2 × 2 matrix X, over the
  /// neighbours j of frame a (Falk & Langer 1998); NaN for fewer than 3 neighbours.
  struct Residual {
    double d2min = NAN;
    std::size_t neighbours = 0;
  };
  /// D²min of every grain between frames a and b.
  std::vector<Residual> residuals(const UnwrappedFrames& frames, std::size_t a, std::size_t b) const;

  struct Summary {
    std::string flow;
    std::size_t frames = 0, grains = 0;
    double from_strain = NAN, frame_interval = NAN;
    bool reconstructed = false;
    double largest_step = 0.0;
    /// MSD against strain lag Δγ, averaged over every time origin, per grain, in d².
    std::vector<double> lags, msd_y, msd_x;
    /// D_yy / (γ̇ d²): half the slope of MSD_y against Δγ over [fit_from, fit_to], averaged over
    /// the origins; its error the larger of blocking's (block_average over the origins) and the
    /// scatter of the means over `diffusion_blocks` segments of origins 2 fit_to long.
    double diffusion = NAN, diffusion_error = NAN;
    std::size_t diffusion_blocks = 0;
    /// MSD_y's slope over the second half of the fit range over that of the first: 1 where the
    /// motion is diffusive, above 1 while it is still super-diffusive.
    double diffusion_linearity = NAN;
    double fit_from = NAN, fit_to = NAN;
    std::size_t fit_lags = 0, origins = 0;
    /// D²min over windows of `window` strain (non-overlapping), each grain of each window.
    double window = NAN, cutoff = NAN;
    std::size_t windows = 0, residuals = 0, skipped = 0;
    double d2min_mean = NAN, d2min_median = NAN, d2min_p90 = NAN;
    /// Histogram of log10 D²min: bin edges and the fraction of residuals per bin.
    std::vector<double> histogram_edges, histogram;
    /// C(r) = ⟨δD_i δD_j⟩ / ⟨δD²⟩ over pairs at distance r (bin centres), and the length of its
    /// exponential decay (fit over C > 0.05 from the first bin).
    std::vector<double> distances, correlation;
    ExponentialFit correlation_fit;
    std::size_t correlation_windows = 0;  ///< the windows C(r) averages (correlation_windows at most)
  };
  const Summary& summary() const { return m_summary; }
  /// The D²min of every grain in each window (window × grain), after compute().
  const std::vector<std::vector<Residual>>& window_residuals() const { return m_windows; }
  /// C(r) averages this many windows at most, spread evenly over the run.
  static constexpr std::size_t correlation_windows = 16;
  /// The first frame of each window.
  const std::vector<std::size_t>& window_starts() const { return m_window_starts; }

 private:
  void mean_square(const UnwrappedFrames& frames, std::size_t interval_frames);
  void nonaffine(const UnwrappedFrames& frames, std::size_t interval_frames);
  void correlate(const UnwrappedFrames& frames);
  Options m_o;
  Summary m_summary;
  std::vector<std::vector<Residual>> m_windows;
  std::vector<std::size_t> m_window_starts;
};

}  // namespace gs::analyze
