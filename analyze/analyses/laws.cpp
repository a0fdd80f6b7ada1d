#include "laws.hpp"

#include <algorithm>
#include <map>

#include "error.hpp"

namespace gs::analyze {

namespace {

std::string verdict(const LineFit& f, double max_chi2) {
  if (f.points < 3) return "fit rejected: fewer than 3 steady homogeneous runs";
  if (!(f.reduced_chi2 <= max_chi2))
    return "law fails: reduced chi^2 " + brief(f.reduced_chi2) + " > " + brief(max_chi2);
  return "linear law holds";
}

}  // namespace

std::vector<LawFit> fit_laws(const std::vector<Rheology>& runs, double max_chi2) {
  std::map<double, std::vector<const Rheology*>> by_eta;
  for (const Rheology& r : runs) by_eta[r.cohesion_number].push_back(&r);
  std::vector<LawFit> out;
  for (const auto& [eta, group] : by_eta) {
    LawFit law;
    law.cohesion_number = eta;
    law.runs = group.size();
    std::vector<double> I, nu, nu_err, mu, mu_err;
    for (const Rheology* r : group) {
      if (!r->law_point()) {
        law.excluded += " " + r->source + " (" + (r->steady ? r->flow_verdict : r->verdict) + "; nu " +
                        brief(r->solid_fraction.mean) + ", mu* " + brief(r->friction.mean) + ")";
        continue;
      }
      I.push_back(r->measured_inertial_number);
      nu.push_back(r->solid_fraction.mean);
      nu_err.push_back(std::max(r->solid_fraction.error, 1e-6));
      mu.push_back(r->friction.mean);
      mu_err.push_back(std::max(r->friction.error, 1e-6));
    }
    law.points = I.size();
    law.dilatancy = fit_line(I, nu, nu_err);
    law.friction = fit_line(I, mu, mu_err);
    law.dilatancy_verdict = verdict(law.dilatancy, max_chi2);
    law.friction_verdict = verdict(law.friction, max_chi2);
    out.push_back(std::move(law));
  }
  return out;
}

}  // namespace gs::analyze
