// The random start of a run (docs/model.md, "Grains and cell").
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "error.hpp"
#include "simulation.hpp"

namespace gs::sim {

Frame random_deposition(const SimParameters& p) {
  p.validate();
  constexpr double pi = std::numbers::pi;
  const auto n = static_cast<std::size_t>(p.grains);
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Frame f;
  f.radius.resize(n);
  double area = 0.0;
  for (auto& r : f.radius) {
    const double d = p.diameter_min + (p.diameter_max - p.diameter_min) * uniform(rng);
    r = 0.5 * d;
    area += pi * r * r;
  }
  // Largest first: random sequential deposition then reaches ν = 0.5 without jamming.
  std::sort(f.radius.begin(), f.radius.end(), std::greater<>());
  // Uniform density chosen so that the mean mass is exactly m = 1.
  const double density = static_cast<double>(n) / area;
  f.mass.resize(n);
  for (std::size_t k = 0; k < n; ++k) f.mass[k] = density * pi * f.radius[k] * f.radius[k];
  // L from the aspect ratio at the expected dense solid fraction 0.8; H from the dilute start.
  const double length = std::sqrt(area / 0.8 * p.aspect_ratio);
  const double height = area / (p.initial_solid_fraction * length);
  f.box = Box(length, height, 0.0);
  // Random sequential deposition without contact, on a grid of cells at least d_max wide.
  const double cell = p.diameter_max;
  const int nx = std::max(1, static_cast<int>(length / cell));
  const int ny = std::max(1, static_cast<int>(height / cell));
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx) * ny);
  f.position.resize(n);
  const auto is_free = [&](std::size_t k, Vec2 r, int cx, int cy) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        for (std::uint32_t other : grid[static_cast<std::size_t>(((cy + dy + ny) % ny) * nx + (cx + dx + nx) % nx)])
          if (norm2(f.box.minimum_image(f.position[other] - r)) <
              (f.radius[k] + f.radius[other]) * (f.radius[k] + f.radius[other]))
            return false;
    return true;
  };
  for (std::size_t k = 0; k < n; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const Vec2 r{uniform(rng) * length, uniform(rng) * height};
      const int cx = std::min(nx - 1, static_cast<int>(r.x / length * nx));
      const int cy = std::min(ny - 1, static_cast<int>(r.y / height * ny));
      if (is_free(k, r, cx, cy)) {
        f.position[k] = r;
        grid[static_cast<std::size_t>(cy * nx + cx)].push_back(static_cast<std::uint32_t>(k));
        placed = true;
      }
    }
    if (!placed)
      throw ParameterError("initial_solid_fraction", "cannot deposit grain " + std::to_string(k) +
                                                         " without contact at solid fraction " +
                                                         show(p.initial_solid_fraction));
  }
  const double rate = p.inertial_number;
  f.velocity.resize(n);
  f.angular_velocity.assign(n, -0.5 * rate);  // the mean spin of simple shear
  for (std::size_t k = 0; k < n; ++k) f.velocity[k] = {rate * (f.position[k].y - 0.5 * height), 0.0};
  f.id.resize(n);
  for (std::size_t k = 0; k < n; ++k) f.id[k] = static_cast<std::int64_t>(k);
  return f;
}

}  // namespace gs::sim
