// The constitutive laws across runs (Rognon et al. §3): ν = ν_max − a I and μ* = μ*_min + b I
// for each η, fitted over the runs that are points of the laws (steady and homogeneous).
#pragma once

#include <string>
#include <vector>

#include "rheology.hpp"
#include "statistics.hpp"

namespace gs::analyze {

/// The laws of one cohesion number.
struct LawFit {
  double cohesion_number = 0.0;
  std::size_t runs = 0;     ///< all runs of this η
  std::size_t points = 0;   ///< those fitted (law points)
  LineFit dilatancy;        ///< ν against the measured I: intercept ν_max, slope −a
  LineFit friction;         ///< μ* against the measured I: intercept μ*_min, slope b
  std::string dilatancy_verdict, friction_verdict;
  /// The runs left out, each with its state, ν and μ* (a localised or fractured flow is a
  /// result, not noise).
  std::string excluded;
};

/// Groups runs by η and fits both laws, weighted by the error bars (at least 1e-6). A law holds
/// when at least 3 runs are fitted and the reduced χ² is at most max_chi2.
std::vector<LawFit> fit_laws(const std::vector<Rheology>& runs, double max_chi2 = 4.0);

}  // namespace gs::analyze
