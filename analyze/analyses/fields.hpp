// Coarse-grained fields (docs/fields.md): Goldhirsch's kernel method on a grid over the sheared
// cell, averaged over frames: solid fraction, density, velocity, and the kinetic and contact
// stress, the contact part spread along each branch vector. The 2D maps behind `profile`'s 1D
// averages.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "frame.hpp"

namespace gs::analyze {

enum class Kernel {
  gaussian,  ///< exp(−r²/2w²)/(2πw²), cut at 3w
  lucy,      ///< Lucy's polynomial (5/πc²)(1 + 3r/c)(1 − r/c)³, cut-off c = w
};
Kernel parse_kernel(const std::string& name);  ///< throws UsageError
const char* kernel_name(Kernel k);

/// The fields on nx × ny nodes at the centres of a grid over the primary cell in fractional
/// coordinates (node (a, b) at x = (a + ½) L/nx, y = (b + ½) H/ny, so the grid follows the
/// breathing cell). Each grain's kernel, and each point of a branch vector, is normalised on
/// the nodes it reaches (Σ_nodes φ ΔA = 1), so that the maps integrate to the cell's totals to
/// round-off: Σ_nodes ν ΔA = the grains' area, Σ σ ΔA = L H σ of the cell (docs/notation.md's
/// σ, the kinetic part about the imposed mean flow u_x = γ̇ (y − H/2), as gs-sim's).
/// Distances to the nodes are minimum images of the Lees–Edwards cell: the images under the
/// shift are exact while the kernel's reach is below half the cell's smaller side.
class CoarseGrainedFields {
 public:
  struct Options {
    Kernel kernel = Kernel::gaussian;
    double width = 1.0;    ///< w (d): the Gaussian's standard deviation, or Lucy's cut-off
    double spacing = 0.0;  ///< grid spacing (d); 0: w/2
  };
  /// Throws UsageError for a non-positive shear rate, width or spacing.
  CoarseGrainedFields(double shear_rate, Options options);

  /// Frames in any order; the first sets the grid. Throws InputError when the kernel reaches
  /// half the cell, or a grid of more than 4 × 10⁷ nodes.
  void add(const Frame& frame);
  /// Throws InputError if no frame was added.
  void finish();

  /// Fields on the grid, row-major (node b * nx + a), averaged over the frames; the velocity is
  /// ⟨momentum⟩/⟨density⟩ (mass-weighted over frames), NaN where no mass came.
  struct Maps {
    std::size_t nx = 0, ny = 0, frames = 0;
    double length = NAN, height = NAN;  ///< L, and the frames' mean H
    std::vector<double> solid_fraction, density, velocity_x, velocity_y;
    /// σ rows (xx, xy, yx, yy), each a map.
    std::array<std::vector<double>, 4> kinetic_stress, contact_stress;
    /// Largest over the frames and fields of |Σ_nodes field ΔA − cell total| / scale (the
    /// check of the normalisation, ~10⁻¹⁵).
    double integral_error = 0.0;
    std::string kernel;
    double width = NAN, spacing = NAN;
    std::size_t branch_points = 0;  ///< points of the longest branch
    /// The maps averaged along x, row by row at s = y/H = (b + ½)/ny (the 1D profiles of
    /// `profile` from the same fields; σ the whole stress, kinetic + contact), and their means
    /// over every node.
    struct Across {
      std::vector<double> s, solid_fraction, sigma_xy, sigma_yy;
      double mean_solid_fraction = NAN, mean_sigma_xy = NAN, mean_sigma_yy = NAN;
    };
    Across across() const;
  };
  const Maps& maps() const { return m_maps; }
  /// Whether the grid is coarser than the kernel (spacing > w/2: the maps alias).
  bool too_coarse() const { return m_too_coarse; }

 private:
  /// One frame's sums on the nodes (the fields times the node area), for a part of its grains.
  struct Sums {
    std::vector<double> nu, rho, px, py;
    std::array<std::vector<double>, 4> kinetic, contact;
    void reset(std::size_t nodes);
    void add(const Sums& other);
  };
  /// Largest relative difference between the integrals of a frame's sums and its totals.
  double integral_error(const Frame& frame, const Sums& sums, double node_area) const;
  double m_rate;
  Options m_o;
  Maps m_maps;
  Sums m_total;  ///< over the frames
  std::vector<Sums> m_parts;  ///< a frame's, per chunk of grains and contacts
  bool m_too_coarse = false;
};

}  // namespace gs::analyze
