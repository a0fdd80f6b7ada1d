// Small synthetic trajectories for the tests.
#pragma once

#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "frame.hpp"

namespace gs::test {

/// A frame of n grains at random positions in the given box, with `contacts` random pairs.
inline Frame random_frame(std::size_t n, std::int64_t step, Box box, std::size_t contacts,
                          unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Frame f;
  f.step = step;
  f.time = 0.01 * static_cast<double>(step);
  f.strain = 0.001 * static_cast<double>(step);
  f.box = box;
  for (std::size_t k = 0; k < n; ++k) {
    Vec2 r{u(rng) * box.length(), u(rng) * box.height()};
    box.wrap(r);
    f.position.push_back(r);
    f.velocity.push_back({u(rng) - 0.5, u(rng) - 0.5});
    f.angular_velocity.push_back(u(rng) - 0.5);
    f.radius.push_back(0.4 + 0.2 * double(k % 7) / 7.0);
    f.mass.push_back(1.0 + 0.01 * double(k % 5));
    f.id.push_back(static_cast<std::int64_t>(k) + 100);
  }
  for (std::size_t c = 0; c < contacts && n > 1; ++c) {
    const auto a = static_cast<std::uint32_t>(c % (n - 1));
    f.contacts.push_back(a, a + 1, u(rng), u(rng) - 0.5, 1e-3 * u(rng));
  }
  return f;
}

inline Observables sample(std::int64_t step) {
  Observables o;
  o.step = step;
  o.time = 0.01 * double(step);
  o.strain = 0.001 * double(step);
  o.stress[0] = 1.1 + 1e-3 * double(step);
  o.stress[1] = 0.3;
  o.stress[2] = 0.29;
  o.stress[3] = 1.0 / 3.0;
  o.pressure = o.stress[3];
  o.solid_fraction = 0.8;
  o.height = 20.0 + 1e-4 * double(step);
  o.coordination = 3.1;
  o.kinetic_energy = 0.7;
  return o;
}

/// A frame of grains (diameters in [0.8, 1.2], unit density scaled so the mean mass is 1)
/// deposited without contact at solid fraction nu in the given box.
inline Frame deposit(std::size_t n, Box box, double nu, unsigned seed, double rate = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Frame f;
  f.box = box;
  const double scale = std::sqrt(nu * box.area() / (n * std::numbers::pi * 0.2533));
  while (f.size() < n) {
    const double r = scale * (0.4 + 0.2 * u(rng));
    const Vec2 x{u(rng) * box.length(), u(rng) * box.height()};
    bool free = true;
    for (std::size_t k = 0; k < f.size() && free; ++k)
      free = norm(box.minimum_image(f.position[k] - x)) > r + f.radius[k];
    if (!free) continue;
    f.position.push_back(x);
    f.radius.push_back(r);
    f.mass.push_back(std::numbers::pi * r * r / (std::numbers::pi * 0.2533));
    f.velocity.push_back({rate * (x.y - 0.5 * box.height()), 0.0});
    f.angular_velocity.push_back(0.0);
    f.id.push_back(static_cast<std::int64_t>(f.size()));
  }
  return f;
}

/// A fresh temporary directory, removed with the object.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("gs-test-" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

}  // namespace gs::test
