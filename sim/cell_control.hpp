// The cell's motion: the Lees–Edwards offset at the imposed shear rate and the height at the
// imposed pressure (docs/model.md).
#pragma once

#include <cmath>
#include <cstdint>

#include "box.hpp"
#include "divergence.hpp"
#include "error.hpp"

namespace gs::sim {

class CellControl {
 public:
  CellControl() = default;
  /// g_P = pressure_damping (infinite: H fixed), γ̇ and dt in reduced units.
  CellControl(double pressure_damping, double shear_rate, double dt)
      : m_damping(pressure_damping), m_shear_rate(shear_rate), m_dt(dt) {}

  /// Holds the height fixed whatever the stress (tests of the bare dynamics).
  void fix_height() { m_controls_pressure = false; }
  bool controls_pressure() const { return m_controls_pressure; }
  void set_controls_pressure(bool on) { m_controls_pressure = on; }

  /// The cell one step after `box` under the stress σ_yy: dH/dt = (σ_yy − P) L / g_P
  /// (stored in height_rate), and δ advanced by γ̇ H' dt. Throws Divergence at `step` if the
  /// height stops being positive.
  Box next(const Box& box, double stress_yy, std::int64_t step, double& height_rate) const {
    Box out = box;
    double new_height = box.height();
    height_rate = 0.0;
    if (m_controls_pressure && std::isfinite(m_damping)) {
      height_rate = (stress_yy - 1.0) * box.length() / m_damping;
      new_height = box.height() + m_dt * height_rate;
      if (!(new_height > 0) || !std::isfinite(new_height))
        throw Divergence(step, "cell height became " + show(new_height));
    }
    const double offset = out.offset() + m_shear_rate * new_height * m_dt;
    if (!std::isfinite(offset)) throw Divergence(step, "the Lees-Edwards offset became " + show(offset));
    out.set_height(new_height);
    out.set_offset(offset);
    return out;
  }

 private:
  double m_damping = 50.0, m_shear_rate = 0.0, m_dt = 0.0;
  bool m_controls_pressure = true;
};

}  // namespace gs::sim
