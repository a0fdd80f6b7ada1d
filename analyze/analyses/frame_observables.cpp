#include "frame_observables.hpp"

#include <cmath>
#include <numbers>

namespace gs::analyze {

namespace {

/// δv of grain k about the mean flow.
Vec2 peculiar_velocity(const Frame& frame, std::size_t k, double shear_rate) {
  return {frame.velocity[k].x - shear_rate * (frame.position[k].y - 0.5 * frame.box.height()), frame.velocity[k].y};
}

}  // namespace

std::array<double, 4> kinetic_stress_sum(const Frame& frame, double shear_rate) {
  std::array<double, 4> sum{0, 0, 0, 0};
  for (std::size_t k = 0; k < frame.size(); ++k) {
    const Vec2 dv = peculiar_velocity(frame, k, shear_rate);
    const double m = frame.mass[k];
    sum[0] += m * dv.x * dv.x;
    sum[1] += m * dv.x * dv.y;
    sum[2] += m * dv.y * dv.x;
    sum[3] += m * dv.y * dv.y;
  }
  return sum;
}

Observables frame_observables(const Frame& frame, double shear_rate) {
  Observables o;
  o.step = frame.step;
  o.time = frame.time;
  o.strain = frame.strain;
  std::array<double, 4> sum = kinetic_stress_sum(frame, shear_rate);
  double grain_area = 0.0, energy = 0.0;
  for (std::size_t k = 0; k < frame.size(); ++k) {
    energy += 0.5 * frame.mass[k] * norm2(peculiar_velocity(frame, k, shear_rate));
    grain_area += std::numbers::pi * frame.radius[k] * frame.radius[k];
  }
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
  o.solid_fraction = grain_area / area;
  o.height = frame.box.height();
  o.coordination = frame.size() ? 2.0 * static_cast<double>(c.size()) / static_cast<double>(frame.size()) : 0.0;
  o.kinetic_energy = energy;
  return o;
}

}  // namespace gs::analyze
