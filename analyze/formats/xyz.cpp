#include "xyz.hpp"

namespace gs::analyze {

void write_xyz(std::ostream& out, const Frame& frame) {
  const bool nu = !frame.local_solid_fraction.empty();
  const Box& box = frame.box;
  out << frame.size() << "\n"
      << "Lattice=\"" << box.length() << " 0 0 " << box.offset() << " " << box.height()
      << " 0 0 0 1\" Origin=\"0 0 -0.5\" "
      << "Properties=species:S:1:pos:R:3:masses:R:1:momenta:R:3:radius:R:1:omega:R:1:id:I:1"
      << (nu ? ":local_solid_fraction:R:1" : "") << " Time=" << frame.time << " Step=" << frame.step
      << " Strain=" << frame.strain << " pbc=\"T T F\"\n";
  for (std::size_t k = 0; k < frame.size(); ++k) {
    const Vec2 r = box.in_parallelogram(frame.position[k]);
    const double m = frame.mass[k];
    out << "X " << r.x << " " << r.y << " 0 " << m << " " << m * frame.velocity[k].x << " "
        << m * frame.velocity[k].y << " 0 " << frame.radius[k] << " " << frame.angular_velocity[k]
        << " " << frame.id[k];
    if (nu) out << " " << frame.local_solid_fraction[k];
    out << "\n";
  }
}

}  // namespace gs::analyze
