#include "contact_law.hpp"

namespace gs::sim {

ContactLaw::ContactLaw(double normal_stiffness, double tangential_stiffness, double friction,
                       double damping_ratio, double surface_energy, Variant variant)
    : m_kernel{normal_stiffness,
               tangential_stiffness,
               friction / tangential_stiffness,
               variant.coulomb_total ? 1.0 : 0.0,
               variant.dashpot_pull ? -INFINITY : 0.0,
               nullptr},
      m_damping_ratio(damping_ratio),
      m_surface_energy(surface_energy) {}

ContactLaw ContactLaw::of(const SimParameters& p, const ContactScales& scales) {
  return ContactLaw(p.stiffness, p.stiffness * p.stiffness_ratio, p.friction, scales.damping_ratio,
                    scales.surface_energy, {p.coulomb_limit == "total", p.dashpot_pull});
}

void ContactLaw::prepare(const std::vector<Pair>& pairs, const Grains& grains) {
  m_constants.resize(pairs.size());
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Pair& q = pairs[p];
    m_constants[p] = pair_constants(grains.mass[q.i], grains.mass[q.j], grains.radius[q.i], grains.radius[q.j]);
  }
}

}  // namespace gs::sim
