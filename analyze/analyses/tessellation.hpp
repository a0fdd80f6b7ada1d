// Radical (Laguerre, power) tessellation of a Lees–Edwards frame with CGAL's
// Regular_triangulation_2 (Epick, weights r²), periodic through image copies within a margin.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "frame.hpp"

namespace gs::analyze {

/// Tag of an image copy in the 32-bit grain index a triangulation vertex carries.
inline constexpr std::uint32_t image_flag = 0x80000000u;

/// The points a periodic tessellation of the frame inserts: every grain k, then its
/// Lees–Edwards copies (x + col L + row δ, y + row H), rows ±1 and three columns each side,
/// that fall within `margin` of the primary cell (which covers margins up to min(L, H) for
/// any δ). Calls visit(k, position, tag), tag = k or k | image_flag.
template <class Visit>
void for_each_copy(const Frame& frame, double margin, Visit&& visit) {
  const Box& box = frame.box;
  const double length = box.length(), height = box.height();
  for (std::size_t k = 0; k < frame.size(); ++k) {
    const Vec2 r = frame.position[k];
    visit(k, r, static_cast<std::uint32_t>(k));
    box.for_each_image(1, 3, [&](ImageShift t) {
      if (t == ImageShift{}) return;
      const Vec2 image = box.image(r, t);
      if (image.x < -margin || image.x > length + margin || image.y < -margin || image.y > height + margin)
        return;
      visit(k, image, static_cast<std::uint32_t>(k) | image_flag);
    });
  }
}

/// Tessellates one frame. CGAL 5.5 has no periodic 2D regular triangulation, so grains whose
/// images (x + n a + m b) fall within `margin` of the primary cell are inserted as copies.
///
/// Verification: each power-cell vertex c of a primary grain is the orthocentre of a face with
/// power radius ρ; a missing point could change it only if it lay within sqrt(ρ² + r_max²) of c.
/// compute() throws InputError if that disk leaves the covered region (primary cell grown by
/// the margin), so a too-small margin is an error, never a wrong area.
///
/// A grain whose power cell is empty (hidden by strongly overlapping neighbours) has area 0
/// and solid fraction 0, and is counted in hidden_count().
class RadicalTessellation {
 public:
  /// Two grains whose power cells share an edge: the cell of `first` borders the cell of the
  /// image of `second` translated by `shift` (Box::lattice_vector).
  struct Neighbour {
    std::uint32_t first, second;
    ImageShift shift;
  };

  /// margin 0 (the default) is automatic: every frame starts from the margin that served the
  /// first frame (1.5 d for that one) and widens to what its unverified cells need. A given
  /// margin > 0 is used as is, and a cell it cannot verify is an error. Throws UsageError for a
  /// negative or non-finite margin.
  explicit RadicalTessellation(double margin = 0.0);
  ~RadicalTessellation();
  RadicalTessellation(RadicalTessellation&&) noexcept;
  RadicalTessellation& operator=(RadicalTessellation&&) noexcept;

  /// Throws InputError if the margin cannot be verified or the areas do not sum to L H
  /// within 1e-10 relative.
  void compute(const Frame& frame);
  /// Starts later frames (automatic margin) where `first` does: the tessellations of parallel
  /// workers then give each frame the cells one tessellation would.
  void start_like(const RadicalTessellation& first);

  const std::vector<double>& areas() const { return m_areas; }
  /// ν_i = π r_i² / A_i (0 for hidden grains).
  const std::vector<double>& solid_fractions() const { return m_solid_fractions; }
  std::size_t hidden_count() const { return m_hidden; }
  std::size_t image_count() const { return m_images; }
  /// The margin of the last compute() (the final one in automatic mode).
  double used_margin() const { return m_used_margin; }
  /// Relative error of Σ A_i against L H.
  double area_error() const { return m_area_error; }
  /// The cell adjacencies of the last compute() on `frame`: every edge of the regular
  /// triangulation with a grain of the primary cell at one end (an adjacency across the cell's
  /// boundary appears once from each side, with opposite shifts).
  std::vector<Neighbour> neighbours(const Frame& frame) const;
  /// Index of the grain whose power cell contains r (r in the primary cell).
  std::size_t locate(Vec2 r) const;

 private:
  /// Tessellates with the given margin; returns the margin the verification needs (≤ margin
  /// when every cell is verified, and only then are the results complete).
  double attempt(const Frame& frame, double margin);
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  double m_margin;
  double m_used_margin = 0.0;
  double m_auto_margin = 1.5;  ///< where automatic frames start: set by the first frame
  bool m_started = false;
  std::vector<double> m_areas, m_solid_fractions;
  std::size_t m_hidden = 0, m_images = 0;
  double m_area_error = 0.0;
};

/// The tessellations of the workers of map_frames (frame_pipeline.hpp), one each. The first
/// frame (which map_frames computes alone) starts every other, so that each frame gets the
/// cells one tessellation would give it on one thread.
class TessellationPool {
 public:
  TessellationPool(double margin, unsigned workers);
  RadicalTessellation& compute(const Frame& frame, unsigned worker);

 private:
  std::vector<RadicalTessellation> m_workers;
  bool m_started = false;
};

/// One frame's cells as a run's summary takes them (TessellationStatistics): ν_i of every
/// grain, the hidden grains, the relative area error and the margin used.
struct TessellatedFrame {
  std::vector<double> solid_fractions;
  std::size_t hidden = 0;
  double area_error = 0.0, margin = 0.0;
};
/// The part of a tessellation that outlives its workspace (for frames computed in parallel).
TessellatedFrame tessellated_frame(const RadicalTessellation& tessellation);

/// The tessellations of a run's frames (`gs-analyze tessellate`): frames, hidden grains, the
/// largest area error, the mean over the frames of each frame's mean ν_i, the smallest
/// positive and the largest ν_i, and the margin of the last frame.
struct TessellationSummary {
  std::size_t frames = 0, hidden_grains = 0;
  double max_area_error = 0.0, mean_local_solid_fraction = NAN;
  double min_local_solid_fraction = INFINITY, max_local_solid_fraction = 0.0, margin = 0.0;
};
class TessellationStatistics {
 public:
  /// margin: the one asked for (0: automatic), reported until a frame is added.
  explicit TessellationStatistics(double margin = 0.0) { m_summary.margin = margin; }
  /// Adds one frame's cells (frames in order).
  void add(const TessellatedFrame& frame);
  std::size_t frames() const { return m_summary.frames; }
  /// The summary over the frames added; InputError when none was.
  TessellationSummary summary() const;

 private:
  TessellationSummary m_summary;
  double m_mean_sum = 0.0;
};

/// Power-cell areas by brute force: clips a large square around each grain by the half-planes of
/// other grain's nearby images. O(N²); the accuracy reference for the tests.
std::vector<double> brute_force_power_areas(const Frame& frame);

/// Power-cell areas with exact constructions (CGAL Epeck: exact orthocentres, exact polygon
/// areas, rounded once at the end), image copies within the given margin. Slow; the reference
/// for the inexact constructions of RadicalTessellation. Throws InputError when a cell reaches
/// the hull of the copies (margin too small).
std::vector<double> exact_power_areas(const Frame& frame, double margin = 3.0);

}  // namespace gs::analyze
