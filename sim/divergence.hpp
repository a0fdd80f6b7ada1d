// The one error of the dynamics: a run that went numerically wrong.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace gs::sim {

/// A run that went numerically wrong (non-finite force, overlap beyond half a radius, a cell
/// that collapsed).
class Divergence : public std::runtime_error {
 public:
  Divergence(std::int64_t at, const std::string& what)
      : std::runtime_error("diverged at step " + std::to_string(at) + ": " + what), step(at) {}
  std::int64_t step;
};

}  // namespace gs::sim
