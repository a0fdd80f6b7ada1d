// Small synthetic trajectories for the tests.
#pragma once

#include <cstdio>
#include <filesystem>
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
