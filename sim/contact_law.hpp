// The contact law (docs/model.md) as a small evaluator: one pair in, forces out. The pair loop in
// simulation.cpp is the only caller; variants (other laws) would be other evaluators.
#pragma once

#include <algorithm>
#include <cmath>

namespace gs::sim {

/// Constants of one pair, fixed when the pair enters the neighbour list.
struct PairConstants {
  double damping;   ///< g_n = 2 ζ sqrt(m_ij k_n), m_ij the reduced mass (restitution e per pair)
  double cohesion;  ///< γ sqrt(2 d_ij), d_ij = 4 r_i r_j / (r_i + r_j): f_c = cohesion sqrt(h)
};

/// Normal spring-dashpot with van der Waals-type cohesion and a Coulomb-limited tangential
/// spring (Rognon et al., §2: f_n = k_n h + g_n dh/dt − γ sqrt(2 h d)).
///
/// The normal force is not clipped at the end of a collision: the dashpot may pull briefly as
/// the grains separate. This keeps the restitution of the linear model exact,
/// e = exp(−ζ π / sqrt(1 − ζ²)), which the tests check; the contact ends when h returns to 0.
/// The Coulomb limit applies to the accumulated tangential displacement ξ:
/// k_t |ξ| ≤ μ f_e with f_e = k_n h, so cohesion does not weaken friction (docs/model.md).
///
/// Two variants, for the tests of docs/validation.md ("Where the transition lives"), are
/// policies of the same evaluator, both off by default:
///  * `coulomb_total` = 1 limits k_t |ξ| by μ max(f_n, 0), f_n the total normal force
///    (dashpot and cohesion included): a pulled contact slides freely;
///  * `viscoelastic_floor` = 0 clips the visco-elastic part k_n h + g_n dh/dt at 0, so the
///    dashpot never pulls; cohesion still does.
/// The defaults leave every operation's result as it was without them (x + 0 y = x and
/// max(x, −∞) = x for the finite values that reach them).
struct ContactLaw {
  double normal_stiffness;      ///< k_n
  double tangential_stiffness;  ///< k_t
  double friction;              ///< μ
  /// μ / k_t, kept here: inside the contact branch the compiler may not hoist the division
  /// out of the pair loop (it could trap where the branch is never taken).
  double friction_over_stiffness;
  double coulomb_total = 0.0;                ///< 0: limit by k_n h; 1: by the total f_n
  double viscoelastic_floor = -INFINITY;     ///< −∞: the dashpot may pull; 0: it may not

  struct Result {
    double normal_force;      ///< f_n, positive = repulsive
    double tangential_force;  ///< −k_t ξ: force on j along t = perp(n)
  };

  /// Dashpot weight of one evaluation (see below). `touching_before`: the pair was in contact
  /// at the previous step.
  ///
  /// Contact onset and end: velocity Verlet applies each force over a window of one step, but
  /// the dashpot force g_n dh/dt does not vanish at h = 0, so a contact that starts or ends
  /// inside a window must be credited for the time it actually spends in contact, or the
  /// restitution scatters by ±8 % with the impact phase at dt = t_c/50 (docs/accuracy.md).
  /// With τ = h / |dh/dt|: a new contact started τ ago and gets 1/2 + τ/dt (its window plus
  /// what the previous window missed); a separating contact ending within the step gets
  /// 1/2 + τ/dt, at most 1; a contact that opened during the last step gets the part of its
  /// window it missed, 1/2 − τ_open/dt (see `opened_weight`). Elsewhere 1: as dt → 0 the
  /// continuum model is unchanged.
  static double dashpot_weight(double h, double dh_dt, double dt, bool touching_before) {
    const double rate = std::abs(dh_dt) * dt;
    if (!(h < rate)) return 1.0;
    if (!touching_before) return 0.5 + h / rate;
    return dh_dt < 0 ? std::min(1.0, 0.5 + h / rate) : 1.0;
  }
  /// Weight of the dashpot alone for a pair that separated during the last step; gap = −h.
  static double opened_weight(double gap, double dh_dt, double dt) {
    const double rate = std::abs(dh_dt) * dt;
    return rate > 0 ? std::max(0.0, 0.5 - gap / rate) : 0.0;
  }

  /// h > 0 the overlap and root_h its square root (the caller takes many at once), dh/dt its
  /// rate, slip the tangential relative displacement at the contact point over the step (added
  /// to ξ, which is then limited in place), dt the step.
  Result evaluate(const PairConstants& pair, double h, double root_h, double dh_dt, double slip,
                  double dt, bool touching_before, double& xi) const {
    const double elastic = normal_stiffness * h;
    const double weight = dashpot_weight(h, dh_dt, dt, touching_before);
    Result r;
    const double viscoelastic = std::max(elastic + weight * pair.damping * dh_dt, viscoelastic_floor);
    r.normal_force = viscoelastic - pair.cohesion * root_h;
    // Branch-free limit (sticking and sliding contacts mix at random in a dense flow):
    // |ξ| ≤ μ k_n h / k_t, or μ max(f_n, 0) / k_t.
    const double cap = std::max(0.0, friction_over_stiffness *
                                         (elastic + coulomb_total * (r.normal_force - elastic)));
    xi = std::min(std::max(xi + slip, -cap), cap);
    r.tangential_force = -tangential_stiffness * xi;
    return r;
  }
};

}  // namespace gs::sim
