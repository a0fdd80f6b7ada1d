// The contact law (docs/model.md) as an evaluator: it owns its parameters and the constants of
// every listed pair, and turns one pair's overlap and relative motion into forces. The force
// pass (sim/force_pass.cpp) is its only caller; another law would be another evaluator with the
// same three calls (prepare, kernel, and the kernel's evaluate and opened_force).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "grains.hpp"
#include "neighbour_list.hpp"
#include "run_parameters.hpp"

namespace gs::sim {

/// Constants of one pair, fixed when the pair enters the neighbour list.
struct PairConstants {
  double damping;   ///< g_n = 2 ζ sqrt(m_ij k_n), m_ij the reduced mass (restitution e per pair)
  double cohesion;  ///< γ sqrt(2 d_ij), d_ij = 4 r_i r_j / (r_i + r_j): f_c = cohesion sqrt(h)
};

/// Normal spring-dashpot with van der Waals-type cohesion and a Coulomb-limited tangential
/// spring (docs/model.md: f_n = k_n h + g_n dh/dt − γ sqrt(2 h d_ij)).
///
/// The normal force is not clipped at the end of a collision: the dashpot may pull briefly as
/// the grains separate. This keeps the restitution of the linear model exact,
/// e = exp(−ζ π / sqrt(1 − ζ²)), which the tests check; the contact ends when h returns to 0.
/// The Coulomb limit applies to the accumulated tangential displacement ξ:
/// k_t |ξ| ≤ μ f_e with f_e = k_n h, so cohesion does not weaken friction (docs/model.md).
///
/// Two variants (docs/validation.md, "Why our transition lies at larger η"), both off by default:
///  * Coulomb limit "total": k_t |ξ| ≤ μ max(f_n, 0), f_n the total normal force (dashpot and
///    cohesion included), so a pulled contact slides freely;
///  * no dashpot pull: the visco-elastic part k_n h + g_n dh/dt is clipped at 0; cohesion
///    still pulls.
/// The defaults leave every operation's result as it is without them (x + 0 y = x and
/// max(x, −∞) = x for the finite values that reach them).
/// The variants of the law (see ContactLaw); the defaults are the law of docs/model.md.
struct ContactVariant {
  bool coulomb_total = false;
  bool dashpot_pull = true;
};

class ContactLaw {
 public:
  using Variant = ContactVariant;

  ContactLaw() = default;
  /// k_n, k_t, μ, the damping ratio ζ and the surface energy γ (docs/model.md).
  ContactLaw(double normal_stiffness, double tangential_stiffness, double friction,
             double damping_ratio, double surface_energy, Variant variant = {});
  /// The law of a run's parameters.
  static ContactLaw of(const SimParameters& p, const ContactScales& scales);

  /// The constants of a pair of grains of masses m_i, m_j and radii r_i, r_j.
  PairConstants pair_constants(double mass_i, double mass_j, double radius_i, double radius_j) const {
    const double reduced = mass_i * mass_j / (mass_i + mass_j);
    const double dij = 4.0 * radius_i * radius_j / (radius_i + radius_j);
    return {2.0 * m_damping_ratio * std::sqrt(reduced * m_kernel.normal_stiffness),
            m_surface_energy * std::sqrt(2.0 * dij)};
  }
  /// The constants of every listed pair (after each rebuild).
  void prepare(const std::vector<Pair>& pairs, const Grains& grains);

  struct Result {
    double normal_force;      ///< f_n, positive = repulsive
    double tangential_force;  ///< −k_t ξ: force on j along t = perp(n)
    /// ∂f_n/∂(dh/dt): the dashpot's weighted g_n, or 0 where the dashpot is clipped (the
    /// pressure control's response of the stress to the cell's rate, sim/cell_control.hpp).
    double rate_response;
  };

  /// What the pair loop holds of the law: scalars and the pairs' constants, trivially copyable
  /// so that a copy lives in registers (a reference would be reloaded after every store).
  struct Kernel {
    double normal_stiffness;      ///< k_n
    double tangential_stiffness;  ///< k_t
    /// μ / k_t, kept here: inside the contact branch the compiler may not hoist the division
    /// out of the pair loop (it could trap where the branch is never taken).
    double friction_over_stiffness;
    double coulomb_total;       ///< 0: limit by k_n h; 1: by the total f_n
    double viscoelastic_floor;  ///< −∞: the dashpot may pull; 0: it may not
    const PairConstants* constants;

    /// h > 0 the overlap and root_h its square root (the caller takes many at once), dh/dt its
    /// rate, slip the tangential relative displacement at the contact point over the step
    /// (added to ξ, which is then limited in place), dt the step, touching_before whether the
    /// pair touched at the previous step.
    Result evaluate(const PairConstants& pair, double h, double root_h, double dh_dt, double slip,
                    double dt, bool touching_before, double& xi) const {
      const double elastic = normal_stiffness * h;
      const double dashpot = dashpot_weight(h, dh_dt, dt, touching_before) * pair.damping;
      Result r;
      const double unclipped = elastic + dashpot * dh_dt;
      const double viscoelastic = std::max(unclipped, viscoelastic_floor);
      r.normal_force = viscoelastic - pair.cohesion * root_h;
      r.rate_response = unclipped > viscoelastic_floor ? dashpot : 0.0;
      // Branch-free limit (sticking and sliding contacts mix at random in a dense flow):
      // |ξ| ≤ μ k_n h / k_t, or μ max(f_n, 0) / k_t.
      const double cap = std::max(0.0, friction_over_stiffness *
                                           (elastic + coulomb_total * (r.normal_force - elastic)));
      xi = std::min(std::max(xi + slip, -cap), cap);
      r.tangential_force = -tangential_stiffness * xi;
      return r;
    }
    /// The same for listed pair p.
    Result evaluate(std::size_t p, double h, double root_h, double dh_dt, double slip, double dt,
                    bool touching_before, double& xi) const {
      return evaluate(constants[p], h, root_h, dh_dt, slip, dt, touching_before, xi);
    }
    /// Normal force on pair p that separated during the last step (gap = −h > 0): the dashpot
    /// impulse of the part of this step's window the contact still filled. Its spring is gone.
    /// `rate_response` receives its ∂f_n/∂(dh/dt).
    double opened_force(std::size_t p, double gap, double dh_dt, double dt, double& rate_response) const {
      rate_response = opened_weight(gap, dh_dt, dt) * constants[p].damping;
      return rate_response * dh_dt;
    }
  };
  Kernel kernel() const {
    Kernel k = m_kernel;
    k.constants = m_constants.data();
    return k;
  }

  /// Dashpot weight of one evaluation. Velocity Verlet applies each force over a window of one
  /// step, but the dashpot force g_n dh/dt does not vanish at h = 0, so a contact that starts
  /// or ends inside a window must be credited for the time it actually spends in contact, or
  /// the restitution scatters by ±8 % with the impact phase at dt = t_c/50 (docs/accuracy.md).
  /// With τ = h / |dh/dt|: a new contact started τ ago and gets 1/2 + τ/dt (its window plus
  /// what the previous window missed); a separating contact ending within the step gets
  /// 1/2 + τ/dt, at most 1; a contact that opened during the last step gets the part of its
  /// window it missed, 1/2 − τ_open/dt (opened_weight). Elsewhere 1: as dt → 0 the continuum
  /// model is unchanged.
  static double dashpot_weight(double h, double dh_dt, double dt, bool touching_before) {
    const double rate = std::abs(dh_dt) * dt;
    if (!(h < rate)) return 1.0;
    if (!touching_before) return 0.5 + h / rate;
    return dh_dt < 0 ? std::min(1.0, 0.5 + h / rate) : 1.0;
  }
  static double opened_weight(double gap, double dh_dt, double dt) {
    const double rate = std::abs(dh_dt) * dt;
    return rate > 0 ? std::max(0.0, 0.5 - gap / rate) : 0.0;
  }

 private:
  Kernel m_kernel{1.0, 0.5, 0.8, 0.0, -INFINITY, nullptr};
  double m_damping_ratio = 0.0, m_surface_energy = 0.0;
  std::vector<PairConstants> m_constants;
};

}  // namespace gs::sim
