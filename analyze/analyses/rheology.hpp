// Steady-state rheology of one run (Rognon et al. §3): ν, σ_yy, S, μ*, z with block-average
// error bars, the steady state's start, and whether the flow is homogeneous (FlowProfile).
#pragma once

#include <string>
#include <vector>

#include "frame.hpp"
#include "profile.hpp"
#include "statistics.hpp"

namespace gs::analyze {

/// The steady state begins once both ν and σ_yy have stopped drifting (MSER on each,
/// statistics.hpp); it is steady when at least 64 samples over a quarter of the run follow and
/// ⟨σ_yy⟩ is P within its error bar (3 σ + 0.02 P, and an error bar below 0.1 P).
///
/// A steady run is a point of the constitutive law only when its flow is homogeneous too:
/// `flow_state` is the state of FlowProfile over the steady frames ("homogeneous",
/// "localised" or "fractured"), or "unknown" when the profile was not asked for or the run has
/// no frames.
struct Rheology {
  std::string source;
  double inertial_number = NAN, cohesion_number = NAN, measured_inertial_number = NAN;
  double steady_strain = 0.0;
  std::size_t samples = 0, steady_samples = 0;
  Estimate solid_fraction, pressure, shear_stress, friction, coordination;
  bool steady = false;
  std::string verdict;
  std::string flow_state = "unknown";
  std::string flow_verdict;
  double localisation = NAN, loosest_ratio = NAN;

  /// The flow state and its figures from the profile of the steady frames (finished).
  void take_flow(const FlowProfile& flow);
  /// Steady, and homogeneous (or of unknown profile): a point of the laws.
  bool law_point() const { return steady && (flow_state == "homogeneous" || flow_state == "unknown"); }
};

/// The steady-state rheology of a series of observable samples (in strain order) of a run at
/// imposed I and η: where the steady state starts, the block averages over it, and the verdict.
/// Throws InputError for fewer than 16 samples.
Rheology steady_rheology(const std::vector<Observables>& samples, double inertial_number,
                         double cohesion_number);

}  // namespace gs::analyze
