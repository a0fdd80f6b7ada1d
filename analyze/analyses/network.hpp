// The contact network behind the stress (docs/structure.md, "The contact network"): the stress
// split by the kind of force and of contact, the fabric and force anisotropies with the
// stress–force–fabric relation, the force and friction statistics, rattlers, and the pair
// correlation g(r) of the centres.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "frame.hpp"
#include "statistics.hpp"

namespace gs::analyze {

/// A 2 × 2 tensor, row-major xx, xy, yx, yy.
using Tensor = std::array<double, 4>;

/// A second-order anisotropy: the deviator 2-vector (a cos 2θ, a sin 2θ) of a Fourier term
/// 1 + a cos 2(θ − θ_0), θ_0 ∈ [0°, 180°) its direction from the x axis.
struct Anisotropy {
  double c = 0.0, s = 0.0;  ///< a cos 2θ_0, a sin 2θ_0
  double magnitude() const { return std::hypot(c, s); }
  double direction_deg() const;
  Anisotropy operator-(const Anisotropy& o) const { return {c - o.c, s - o.s}; }
};

/// The friction law a contact's mobilisation is measured against: |f_t| / (μ f_limit), f_limit
/// = k_n h (the elastic limit, gs-sim's default) or max(f_n, 0) (the total-force limit, as
/// LAMMPS's granular pair styles apply it). Unknown when μ (or, for the elastic limit, k_n) is
/// not finite: the mobilisation is then not measured.
struct FrictionLimit {
  double friction = NAN;   ///< μ
  double stiffness = NAN;  ///< k_n / P (reduced units)
  bool total = false;      ///< limit by the total normal force
  bool known() const { return std::isfinite(friction) && friction > 0 && (total || std::isfinite(stiffness)); }
};

/// One frame's network. Stresses are divided by the cell's area; each part is the sum over its
/// contacts of f ⊗ r_ij (force on j from i, branch r_ij = r_j − r_i), as docs/notation.md writes
/// the stress, so that kinetic + contact is the frame's stress and each split of the contact
/// part adds up to it.
struct NetworkFrame {
  double strain = 0.0;
  std::size_t grains = 0, contacts = 0;
  Tensor kinetic{}, contact{};
  /// The contact part by force (normal f_n n ⊗ r, tangential f_t t ⊗ r) and by the contact's
  /// sign of f_n: compressive (f_n ≥ 0) or tensile (f_n < 0, held by cohesion or the dashpot).
  Tensor normal_compressive{}, normal_tensile{}, tangential_compressive{}, tangential_tensile{};
  /// The contact part by |f_n| above (strong) or at most (weak) the frame's mean |f_n|.
  Tensor strong{}, weak{};
  std::size_t tensile_contacts = 0, strong_contacts = 0;
  double mean_normal_force = 0.0, mean_abs_normal_force = 0.0, mean_branch = 0.0;

  /// Anisotropies of the contact orientations (c), the normal forces (n), the tangential
  /// forces (t) and the branch lengths (l), from the fabric tensor ⟨n ⊗ n⟩ and its weighted
  /// forms (NetworkAnalysis).
  Anisotropy fabric, normal, tangential, branch;
  /// σ_yy, μ* = −σ_xy/σ_yy of the whole stress; the stress–force–fabric estimate of μ* with
  /// the directions, and the aligned form (a_c + a_n + a_t + a_l)/2 (the contact stress's
  /// deviator ratio q/p when all four share one direction) beside the measured q/p.
  double pressure = 0.0, mu = 0.0, mu_sff = 0.0, mu_sff_aligned = 0.0, q_over_p = 0.0;

  /// The frame's sums behind the anisotropies (NetworkAnalysis): Σ n ⊗ n, Σ f_n n ⊗ n,
  /// Σ f_t sym(t ⊗ n), Σ l n ⊗ n, Σ f_n and Σ l over its contacts, so that frames add up.
  Tensor fabric_sum{}, normal_sum{}, tangential_sum{}, branch_sum{};
  double normal_force_sum = 0.0, branch_length_sum = 0.0;

  /// Grains with fewer than two contacts; the coordination 2 N_c*/N* of the others, N_c* the
  /// contacts between two of them (contacts_between).
  std::size_t rattlers = 0, contacts_between = 0;
  double coordination = 0.0, coordination_without_rattlers = 0.0;

  /// Friction: contacts where the limit is positive, those at it (sliding), and those where it
  /// is 0 (a tensile contact under the total-force limit carries no friction).
  std::size_t frictioned = 0, sliding = 0, unfrictioned = 0;

  /// Histograms: f_n / ⟨f_n⟩ in bins of force_bin, bin k of force_histogram holding
  /// [(force_first + k) force_bin, (force_first + k + 1) force_bin); mobilisation on [0, 1]
  /// (mobilisation_bins, the last one closed); per orientation bin of [0°, 180°): the count of
  /// contacts and their sums of f_n, f_t and l; pair counts of g(r).
  std::int64_t force_first = 0;
  std::vector<double> force_histogram;
  std::vector<double> mobilisation_histogram;
  std::vector<double> angle_count, angle_normal, angle_tangential, angle_branch;
  std::vector<double> pair_counts;
  double pair_norm = 0.0;  ///< N (N − 1) / A for g(r)
};

/// The network analysis of a run: per frame (measure, thread-safe) and over frames (add, in
/// order), with block-average errors over the frames (statistics.hpp).
///
/// Anisotropies (Rothenburg & Bathurst 1989; Radjai et al. 1998; Azéma & Radjai 2014), from
/// tensors over the contacts: F = ⟨n ⊗ n⟩, χ_n = ⟨f_n n ⊗ n⟩/⟨f_n⟩, χ_t = ⟨f_t sym(t ⊗ n)⟩/⟨f_n⟩,
/// χ_l = ⟨l n ⊗ n⟩/⟨l⟩. With A(X) = 4 dev(X)/tr(X) as a 2-vector: a_c = A(F), a_n = A(χ_n) −
/// A(F), a_t = A(χ_n + χ_t) − A(χ_n), a_l = A(χ_l) − A(F). For P(θ) ∝ 1 + a_c cos 2(θ − θ_c),
/// ⟨f_n⟩(θ) ∝ 1 + a_n cos 2(θ − θ_n), ⟨f_t⟩(θ) = −⟨f_n⟩ a_t sin 2(θ − θ_t), ⟨l⟩(θ) ∝ 1 + a_l
/// cos 2(θ − θ_l) these are the Fourier coefficients (to first order for a_n, a_t, a_l). The
/// contact stress is then, to first order and with l and f uncorrelated at each θ,
/// σ_c = p_c [I + ½ Σ_k a_k Q(θ_k)], Q(θ) = [[cos 2θ, sin 2θ], [sin 2θ, −cos 2θ]], so
/// μ*_sff = −½ Σ a_k sin 2θ_k / (1 − ½ Σ a_k cos 2θ_k); its error against the measured μ* is
/// what the relation leaves out (second-order terms, l–f correlations, the kinetic stress).
class NetworkAnalysis {
 public:
  struct Options {
    std::size_t angle_bins = 18;          ///< orientation bins over [0°, 180°)
    double force_bin = 0.1;               ///< width of the f_n/⟨f_n⟩ bins
    std::size_t mobilisation_bins = 20;   ///< bins of |f_t|/(μ f_limit) over [0, 1]
    double rdf_bin = 0.05;                ///< g(r) bin, d
    double rdf_max = 5.0;                 ///< largest r of g(r), d (0: no g(r))
    /// g(r) from every rdf_every-th frame analysed (the command's choice): g(r) to 5 d costs
    /// several times a frame's read, and its average converges over far fewer frames than the
    /// network's fluctuations need (docs/structure.md).
    std::size_t rdf_every = 10;
  };
  /// shear_rate: γ̇ (the kinetic stress is about the mean flow). Throws UsageError for options
  /// out of range (non-positive bins, more than 10⁶ bins of anything, a non-finite rate).
  NetworkAnalysis(double shear_rate, FrictionLimit limit, Options options);

  /// One frame's network, with g(r) when `pair_correlation` (and rdf_max > 0). Throws
  /// InputError for a frame without contacts or whose g(r) range exceeds half its smaller
  /// cell side.
  NetworkFrame measure(const Frame& frame, bool pair_correlation = true) const;
  void add(NetworkFrame frame);

  std::size_t frames() const { return m_frames.size(); }
  const std::vector<NetworkFrame>& per_frame() const { return m_frames; }
  const Options& options() const { return m_options; }
  const FrictionLimit& limit() const { return m_limit; }

  /// The steady-state summary over the frames added (at least one; InputError otherwise).
  /// Every quantity is one estimator, the ratio of the frames' totals (μ* = −Σσ_xy/Σσ_yy, as
  /// `rheology`; a share = Σ part_yy / Σσ_yy; an anisotropy from the summed tensors; a
  /// fraction = Σ count / Σ count), so that frames whose σ_yy or ⟨f_n⟩ is near 0 (a fractured
  /// cell) weigh as little as they carry; its error is a jackknife over 16 contiguous blocks of
  /// frames (as many as there are frames when fewer), blocks long enough to hold the frames'
  /// correlation at a campaign run's 400–800 frames.
  struct Summary {
    std::size_t frames = 0;
    double from_strain = 0.0, to_strain = 0.0;
    Estimate pressure, mu, kinetic_share_p, kinetic_share_mu;
    /// Shares of P (σ_yy part / σ_yy) and of μ* (−σ_xy part / σ_yy) by part, in the order of
    /// part_names.
    std::vector<std::string> part_names;
    std::vector<Estimate> share_p, share_mu;
    Estimate a_c, a_n, a_t, a_l;
    double theta_c = 0, theta_n = 0, theta_t = 0, theta_l = 0;  ///< of the frame-averaged 2-vectors, degrees
    Estimate mu_sff, mu_sff_aligned, q_over_p, sff_error, sff_aligned_error;
    Estimate tensile_fraction, strong_fraction, rattler_fraction, coordination, coordination_without_rattlers;
    Estimate sliding_fraction, unfrictioned_fraction;  ///< of all contacts (NaN when the limit is unknown)
    /// Distributions over all the frames: f_n/⟨f_n⟩ (bin centres and probability density),
    /// mobilisation (bin centres and density; empty when the limit is unknown), the angular
    /// averages (bin centres in degrees; P(θ) as a density in 1/rad; ⟨f_n⟩(θ)/⟨f_n⟩,
    /// ⟨f_t⟩(θ)/⟨f_n⟩, ⟨l⟩(θ)/⟨l⟩), g(r).
    std::vector<double> force_x, force_density, mobilisation_x, mobilisation_density;
    std::vector<double> angle_deg, angle_density, angle_normal, angle_tangential, angle_branch;
    std::vector<double> rdf_r, rdf_g;
  };
  Summary summary() const;

 private:
  /// The summary's distributions over every frame's contacts.
  void distributions(Summary& s) const;

  double m_shear_rate;
  FrictionLimit m_limit;
  Options m_options;
  std::vector<NetworkFrame> m_frames;
};

}  // namespace gs::analyze
