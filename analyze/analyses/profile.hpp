// Profiles across the shear cell (v_x, ν, σ_xy, σ_yy, local shear rate against y) and the
// verdict they give on a run: homogeneous, localised (a shear band) or fractured
// (docs/structure.md).
#pragma once

#include <string>
#include <vector>

#include "frame.hpp"

namespace gs::analyze {

/// y-resolved profiles in the cell's own frame: bins of the fractional height s = y / H ∈ [0, 1),
/// so the bins follow the breathing cell. Per frame, in bin b of height Δy = H / B:
///  * u_b = ⟨v_x⟩ / (γ̇ H), mass-weighted over the grains whose centre is in the bin; the
///    homogeneous flow of docs/notation.md has u = s − 1/2;
///  * ν_b, the area of the disks inside the strip (exact disk–strip intersections, images
///    across y = 0 and y = H included) over L Δy;
///  * σ_b = (1/(L Δy)) [Σ_contacts f ⊗ r_ij ℓ_b + Σ_grains m δv ⊗ δv], where ℓ_b is the
///    fraction of the branch vector's height inside the bin (all of it in the bin of i for a
///    horizontal branch) and δv the velocity about the imposed mean flow: the bins' σ
///    average to the cell's stress exactly;
///  * the local shear rate g_b = (u_{b+1} − u_{b−1}) / (2 Δs) in units of γ̇, with the
///    Lees–Edwards jump u(s + 1) = u(s) + 1, so the mean of g over the bins is 1.
/// The profiles are averaged over all frames, and over windows of `window` strain for the
/// verdict, because a band wanders and a run-long average smears it.
///
/// Verdict, from the windows (each window's averaged profiles):
///  * localisation index Λ = RMS over the bins of (g_b − 1); a window is banded when Λ >
///    `localised_above`;
///  * a window is fractured when its loosest bin has ν_b < `fractured_below` × the window's
///    mean ν: a layer across the whole length of the cell that is much looser than the rest;
///  * the run is "fractured" if at least half its windows are, else "localised" if at least
///    half are banded, else "homogeneous".
class FlowProfile {
 public:
  struct Options {
    std::size_t bins = 0;          ///< 0: automatic, about 4 d per bin (at least 4 bins)
    double window = 2.0;           ///< strain per verdict window
    double localised_above = 0.5;  ///< Λ of a banded window
    double fractured_below = 0.6;  ///< ν_b / ν of a fractured window
  };
  /// shear_rate is γ̇ (the frames' u and g are in its units). Throws UsageError for a
  /// non-positive shear rate or window, or thresholds out of range.
  FlowProfile(double shear_rate, Options options);

  /// Frames in increasing strain.
  void add(const Frame& frame);
  /// Averages, windows and the verdict; throws InputError if no frame was added.
  void finish();

  std::size_t bins() const { return m_bins; }
  std::size_t frames() const { return m_frames; }
  std::vector<double> centres() const;  ///< s of each bin's centre
  const std::vector<double>& velocity() const { return m_u; }
  const std::vector<double>& solid_fraction() const { return m_nu; }
  const std::vector<double>& shear_stress() const { return m_sxy; }  ///< σ_xy per bin
  const std::vector<double>& normal_stress() const { return m_syy; } ///< σ_yy per bin
  const std::vector<double>& shear_rate() const { return m_g; }      ///< g_b / γ̇

  struct Window {
    double from_strain = 0.0, to_strain = 0.0;
    double localisation = 0.0;   ///< Λ
    double loosest_ratio = 1.0;  ///< min_b ν_b / mean ν
    std::size_t loosest_bin = 0;
  };
  const std::vector<Window>& windows() const { return m_windows; }
  double banded_fraction() const { return m_banded; }
  double fractured_fraction() const { return m_fractured; }
  /// Medians over the windows.
  double localisation() const { return m_localisation; }
  double loosest_ratio() const { return m_loosest; }
  /// "homogeneous", "localised" or "fractured".
  const std::string& state() const { return m_state; }
  /// One line with the numbers behind the state.
  const std::string& verdict() const { return m_verdict; }

  /// Everything above after finish(), the windows as columns.
  struct Summary {
    std::size_t frames = 0, bins = 0;
    std::vector<double> s, v_x, solid_fraction, sigma_xy, sigma_yy, local_shear_rate;
    std::vector<double> window_from, window_to, window_localisation, window_loosest_ratio;
    double localisation = 0.0, loosest_ratio = 1.0, banded_fraction = 0.0, fractured_fraction = 0.0;
    std::string state, verdict;
  };
  Summary summary() const;

 private:
  struct Sums {
    std::vector<double> mass, momentum, area, sxy, syy;
    std::size_t frames = 0;
    double first = 0.0, last = 0.0;
    void reset(std::size_t bins);
  };
  void close_window();
  static void profiles(const Sums& s, std::vector<double>& u, std::vector<double>& nu,
                       std::vector<double>& g);

  double m_rate;
  Options m_options;
  std::size_t m_bins = 0;
  std::size_t m_frames = 0;
  Sums m_total, m_window;
  std::vector<double> m_u, m_nu, m_sxy, m_syy, m_g;
  std::vector<Window> m_windows;
  double m_banded = 0.0, m_fractured = 0.0, m_localisation = 0.0, m_loosest = 1.0;
  std::string m_state, m_verdict;
};

}  // namespace gs::analyze
