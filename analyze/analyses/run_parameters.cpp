#include "run_parameters.hpp"

#include <cmath>

namespace gs::analyze {

double numeric_parameter(const Parameters& p, const std::string& key, double fallback) {
  const auto it = p.find(key);
  if (it == p.end()) return fallback;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return fallback;
  }
}

double shear_rate_of(const Parameters& p) {
  const double rate = numeric_parameter(p, "inertial_number", NAN);
  return rate > 0 && std::isfinite(rate) ? rate : NAN;
}

bool tangential_forces_absent(const Parameters& p) {
  const auto it = p.find("import_tangential_force");
  return it != p.end() && it->second == "absent";
}

}  // namespace gs::analyze
