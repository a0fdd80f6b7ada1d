#include "frame_observables.hpp"

#include "observables.hpp"

#include <cmath>
#include <numbers>

namespace gs::analyze {

std::array<double, 4> kinetic_stress_sum(const Frame& frame, double shear_rate) {
  GrainSums sums;
  const double half_height = 0.5 * frame.box.height();
  for (std::size_t k = 0; k < frame.size(); ++k)
    sums.add(frame.position[k], frame.velocity[k], frame.mass[k], frame.radius[k], shear_rate, half_height);
  return sums.kinetic;
}

Observables frame_observables(const Frame& frame, double shear_rate) {
  Observables o;
  o.step = frame.step;
  o.time = frame.time;
  o.strain = frame.strain;
  GrainSums grains;  // lib/observables.hpp, as gs-sim's samples
  const double half_height = 0.5 * frame.box.height();
  for (std::size_t k = 0; k < frame.size(); ++k)
    grains.add(frame.position[k], frame.velocity[k], frame.mass[k], frame.radius[k], shear_rate, half_height);
  std::array<double, 4> sum = grains.kinetic;
  const ContactList& c = frame.contacts;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec2 r = frame.box.minimum_image(frame.position[c.j[k]] - frame.position[c.i[k]]);
    const Vec2 n = r * (1.0 / norm(r));
    const Vec2 f = c.normal_force[k] * n + c.tangential_force[k] * perp(n);
    sum[0] += f.x * r.x;
    sum[1] += f.x * r.y;
    sum[2] += f.y * r.x;
    sum[3] += f.y * r.y;
  }
  const double area = frame.box.area();
  for (int k = 0; k < 4; ++k) o.stress[k] = sum[k] / area;
  o.pressure = o.stress[3];
  o.solid_fraction = solid_fraction(grains, frame.box);
  o.height = frame.box.height();
  o.coordination = coordination(c.size(), frame.size());
  o.kinetic_energy = grains.energy;
  return o;
}

}  // namespace gs::analyze
