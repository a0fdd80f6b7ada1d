#include "grains.hpp"

namespace gs::sim {

void Grains::set_inertia() {
  const std::size_t n = size();
  inertia.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double moment = 0.5 * mass[k] * radius[k] * radius[k];  // disk
    inertia[k] = {1.0 / mass[k], 1.0 / moment, mass[k]};
  }
  force.assign(n, Vec2{});
  torque.assign(n, 0.0);
}

void Grains::permute(const std::vector<std::uint32_t>& order, double dt) {
  auto apply = [&](auto& v) {
    auto copy = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = copy[order[k]];
  };
  apply(position);
  apply(velocity);
  apply(force);
  apply(omega);
  apply(torque);
  apply(radius);
  apply(mass);
  apply(inertia);
  apply(id);
  apply(image);
  apply(original);
  std::vector<GrainView> old;
  if (view.size() == order.size()) old.swap(view);  // at the start there are no views yet
  view.resize(size());
  for (std::size_t k = 0; k < view.size(); ++k) {
    refresh_view(k, dt);
    if (!old.empty()) view[k].velocity_end = old[order[k]].velocity_end;
  }
}

void Grains::refresh_view(std::size_t k, double dt) {
  view[k] = {position[k], velocity[k], velocity[k] + (0.5 * dt * inertia[k].inverse_mass) * force[k],
             omega[k], radius[k]};
}

void Grains::sync_from_views() {
  for (std::size_t k = 0; k < view.size(); ++k) {
    position[k] = view[k].position;
    velocity[k] = view[k].velocity;
    omega[k] = view[k].omega;
  }
}

}  // namespace gs::sim
