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

  /// The dashpots' response to the cell's rate taken into the update (the default), or not:
  /// the plain explicit update, kept to measure the loop it removes (tests/bench/pressure_loop).
  void set_rate_response(bool on) { m_rate_response = on; }

  /// The loop gain λ = G L / (g_P H) of a contact stress whose response to the dilation rate
  /// is G = −∂σ_yy/∂(Ḣ/H) (docs/model.md, "Pressure control"): the explicit update oscillates
  /// from step to step by a factor −λ, so it diverges wherever λ > 1.
  double loop_gain(const Box& box, double rate_gain) const {
    if (!m_controls_pressure || !std::isfinite(m_damping)) return 0.0;
    return rate_gain * box.length() / (m_damping * box.height());
  }

  /// The cell one step after `box` under the stress σ_yy, measured in `box` while its height
  /// moved at `height_rate` (Ḣ_k, replaced by Ḣ_{k+1}), whose contact part responds to the
  /// dilation rate as rate_gain = −∂σ_yy/∂(Ḣ/H) ≥ 0 (the dashpots). The control is
  /// dH/dt = (σ_yy − P) L / g_P with σ_yy taken at the rate it sets, not at the last one:
  /// Ḣ_{k+1} = Ḣ_k + ((σ_yy − P) L/g_P − Ḣ_k) / (1 + λ), λ = loop_gain. δ advances by
  /// γ̇ H' dt. Throws Divergence at `step` if the height stops being positive.
  Box next(const Box& box, double stress_yy, double rate_gain, std::int64_t step, double& height_rate) const {
    Box out = box;
    double new_height = box.height();
    if (m_controls_pressure && std::isfinite(m_damping)) {
      const double target = (stress_yy - 1.0) * box.length() / m_damping;
      const double gain = loop_gain(box, rate_gain);
      if (m_rate_response && gain > 0.0) height_rate += (target - height_rate) / (1.0 + gain);
      else height_rate = target;
      new_height = box.height() + m_dt * height_rate;
      if (!(new_height > 0) || !std::isfinite(new_height))
        throw Divergence(step, "cell height became " + show(new_height));
    } else {
      height_rate = 0.0;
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
  bool m_rate_response = true;
};

}  // namespace gs::sim
