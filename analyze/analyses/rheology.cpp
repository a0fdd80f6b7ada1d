#include "rheology.hpp"

#include <algorithm>
#include <cmath>

#include "error.hpp"
#include "observables.hpp"

namespace gs::analyze {

void Rheology::take_flow(const FlowProfile& flow) {
  flow_state = flow.state();
  flow_verdict = flow.verdict();
  localisation = flow.localisation();
  loosest_ratio = flow.loosest_ratio();
}

Rheology steady_rheology(const std::vector<Observables>& o, double inertial_number, double cohesion_number) {
  Rheology r;
  if (o.size() < 16)
    throw InputError("only " + std::to_string(o.size()) + " observable samples; rheology needs at least 16");
  for (std::size_t k = 0; k < o.size(); ++k) {
    const Observables& x = o[k];
    const char* bad = !std::isfinite(x.pressure)         ? "sigma_yy"
                      : !std::isfinite(x.stress[1])      ? "sigma_xy"
                      : !std::isfinite(x.solid_fraction) ? "the solid fraction"
                      : !std::isfinite(x.coordination)   ? "the coordination"
                      : !std::isfinite(x.strain)         ? "the strain"
                                                          : nullptr;
    if (bad)
      throw InputError("observable sample " + std::to_string(k) + " (step " + std::to_string(x.step) +
                       "): " + bad + " is not finite");
  }
  r.samples = o.size();
  r.inertial_number = inertial_number;
  r.cohesion_number = cohesion_number;
  std::vector<double> nu, p;
  for (const auto& s : o) {
    nu.push_back(s.solid_fraction);
    p.push_back(s.pressure);
  }
  // The steady state begins once both ν and σ_yy have stopped drifting.
  const std::size_t start = std::max(steady_state_start(nu), steady_state_start(p));
  r.steady_strain = o[start].strain;
  std::vector<double> sn, sp, ss, sm, sz;
  for (std::size_t k = start; k < o.size(); ++k) {
    sn.push_back(o[k].solid_fraction);
    sp.push_back(o[k].pressure);
    ss.push_back(-o[k].stress[1]);  // S = −σ_xy (docs/notation.md)
    sz.push_back(o[k].coordination);
  }
  r.steady_samples = sn.size();
  r.solid_fraction = block_average(sn);
  r.pressure = block_average(sp);
  r.shear_stress = block_average(ss);
  // μ* = ⟨S⟩/⟨P⟩, a ratio of means: the mean of S/P is biased where P fluctuates. Its error
  // comes from blocking the linearised series S − μ* P (delta method).
  const double mu = effective_friction(r.shear_stress.mean, r.pressure.mean);
  for (std::size_t k = 0; k < ss.size(); ++k) sm.push_back((ss[k] - mu * sp[k]) / r.pressure.mean);
  r.friction = block_average(sm);
  r.friction.mean = mu;
  r.coordination = block_average(sz);
  // Measured I uses the mean pressure actually reached: I = γ̇ sqrt(m / ⟨σ_yy⟩).
  r.measured_inertial_number = r.inertial_number / std::sqrt(r.pressure.mean);
  const double span = o.back().strain - r.steady_strain;
  if (r.steady_samples < 64 || span < 0.25 * (o.back().strain - o.front().strain)) {
    r.verdict = "not steady: only " + std::to_string(r.steady_samples) + " samples over strain " +
                brief(span) + " after the transient; run longer";
  } else if (std::abs(r.pressure.mean - 1.0) > 3.0 * r.pressure.error + 0.02) {
    r.verdict = "pressure not controlled: <sigma_yy> = " + brief(r.pressure.mean) + " ± " +
                brief(r.pressure.error);
  } else if (r.pressure.error > 0.1) {
    // An oscillating cell height gives a mean near P with an error bar so wide that it cannot
    // tell (a barostat that flips from step to step: gs-sim before its update took in the
    // dashpots, docs/model.md "Pressure control", or another engine's): not a controlled
    // pressure either.
    r.verdict = "pressure not controlled: <sigma_yy> = " + brief(r.pressure.mean) + " ± " +
                brief(r.pressure.error) + ", an error bar above 10 % of P (oscillating cell)";
  } else {
    r.steady = true;
    r.verdict = "steady";
  }
  return r;
}

}  // namespace gs::analyze
