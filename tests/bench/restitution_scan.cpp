// Restitution of binary collisions against the time step, over impact phases and pair masses:
// the data behind docs/accuracy.md (the test BinaryCollisionRestitutionIsPointOne checks the
// default step). Prints: dt/t_c, pair, minimum e, maximum e, steps per collision.
#include <cstdio>

#include "simulation.hpp"

using namespace gs;
using namespace gs::sim;

int main() {
  SimParameters p;
  p.inertial_number = 1e-12;  // no shear
  p.friction = 0.0;
  std::printf("# dt/t_c pair e_min e_max\n");
  for (double fraction : {0.1, 0.05, 0.02, 0.01, 0.005}) {
    p.time_step = fraction;
    for (int unequal = 0; unequal < 2; ++unequal) {
      double lowest = 1.0, highest = 0.0;
      for (int phase = 0; phase < 20; ++phase) {
        Frame f;
        f.box = Box(20, 20, 0);
        const double gap = 0.001 + 0.0005 * phase;  // sweeps the impact over a time step
        if (unequal) {
          f.radius = {0.4, 0.6};
          f.mass = {0.64, 1.44};
          f.position = {{9.6 - gap / 2, 10}, {10.6 + gap / 2, 10}};
        } else {
          f.radius = {0.5, 0.5};
          f.mass = {1, 1};
          f.position = {{9.5 - gap / 2, 10}, {10.5 + gap / 2, 10}};
        }
        f.velocity = {{0.25, 0}, {-0.25, 0}};
        f.angular_velocity = {0, 0};
        f.id = {0, 1};
        Simulation s(p, f);
        s.fix_height();
        for (int k = 0; k < 400000 && s.positions()[1].x - s.positions()[0].x < 1.02; ++k) s.step();
        const double e = (s.velocities()[1].x - s.velocities()[0].x) / 0.5;
        lowest = std::min(lowest, e);
        highest = std::max(highest, e);
      }
      std::printf("%.3f %s %.5f %.5f\n", fraction, unequal ? "d=0.8/1.2" : "d=1/1", lowest, highest);
    }
  }
}
