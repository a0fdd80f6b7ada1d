#include "reports.hpp"

namespace gs::analyze {

Json estimate_json(const Estimate& e) {
  return Json().number("mean", e.mean).number("error", e.error).boolean("plateau", e.plateau);
}

Json anisotropy_json(const Estimate& a, double direction) {
  return Json().number("mean", a.mean).number("error", a.error).number("direction_deg", direction);
}

Json fit_json(const ExponentialFit& f) {
  return Json()
      .number("scale", f.holds ? f.scale : NAN)
      .number("scale_error", f.holds ? f.scale_error : NAN)
      .number("amplitude", f.amplitude)
      .number("range_min", f.x_min)
      .number("range_max", f.x_max)
      .integer("points", static_cast<long long>(f.points))
      .number("residual", f.residual)
      .boolean("holds", f.holds)
      .text("verdict", f.verdict);
}

Json tessellate_json(const TessellationSummary& t) {
  return Json()
      .integer("frames", static_cast<long long>(t.frames))
      .integer("hidden_grains", static_cast<long long>(t.hidden_grains))
      .number("max_area_error", t.max_area_error)
      .number("mean_local_solid_fraction", t.mean_local_solid_fraction)
      .number("min_local_solid_fraction", t.min_local_solid_fraction)
      .number("max_local_solid_fraction", t.max_local_solid_fraction)
      .number("margin", t.margin);
}

Json correlate_json(const LocalSolidFractionCorrelation::Summary& s, const std::string& frames_from,
                    const std::string& method) {
  return Json()
      .integer("frames", static_cast<long long>(s.frames))
      .number("from_strain", s.from_strain)
      .number("to_strain", s.to_strain)
      .text("frames_from", frames_from)
      .text("method", method)
      .number("spacing", s.spacing)
      .array("R", s.radii)
      .array("F", s.values)
      .number("anisotropy", s.anisotropy)
      .object("correlation_length", fit_json(s.fit));
}

Json persistence_json(const std::string& source, const ContactPersistence::Summary& s, const std::string& frames_from) {
  return Json()
      .text("source", source)
      .integer("frames", static_cast<long long>(s.frames))
      .number("from_strain", s.from_strain)
      .text("frames_from", frames_from)
      .array("T", s.time_lags)
      .array("D", s.strain_lags)
      .array("P", s.values)
      .object("persistence_strain", fit_json(s.fit));
}

Json fields_json(const std::string& source, const CoarseGrainedFields::Maps& m, const std::string& basis,
                 const std::string& output) {
  const CoarseGrainedFields::Maps::Across a = m.across();
  return Json()
      .text("source", source)
      .text("frames_from", basis)
      .integer("frames", static_cast<long long>(m.frames))
      .text("kernel", m.kernel)
      .number("width", m.width)
      .number("spacing", m.spacing)
      .integer("nx", static_cast<long long>(m.nx))
      .integer("ny", static_cast<long long>(m.ny))
      .number("integral_error", m.integral_error)
      .number("mean_solid_fraction", a.mean_solid_fraction)
      .number("mean_sigma_xy", a.mean_sigma_xy)
      .number("mean_sigma_yy", a.mean_sigma_yy)
      .text("output", output)
      .object("across", Json()
                            .array("s", a.s)
                            .array("solid_fraction", a.solid_fraction)
                            .array("sigma_xy", a.sigma_xy)
                            .array("sigma_yy", a.sigma_yy));
}

Json motion_json(const std::string& source, const GrainMotion::Summary& s, const std::string& frames_from) {
  const auto count = [](std::size_t v) { return static_cast<long long>(v); };
  return Json()
      .text("source", source)
      .integer("frames", count(s.frames))
      .integer("grains", count(s.grains))
      .number("from_strain", s.from_strain)
      .text("frames_from", frames_from)
      .number("frame_interval", s.frame_interval)
      .text("affine_flow", s.flow)
      .boolean("image_counts_reconstructed", s.reconstructed)
      .number("largest_step", s.largest_step)
      .array("strain_lag", s.lags)
      .array("msd_y", s.msd_y)
      .array("msd_x", s.msd_x)
      .object("diffusion", Json()
                               .number("D_yy", s.diffusion)
                               .number("error", s.diffusion_error)
                               .number("fit_from", s.fit_from)
                               .number("fit_to", s.fit_to)
                               .integer("lags", count(s.fit_lags))
                               .integer("origins", count(s.origins))
                               .integer("blocks", count(s.diffusion_blocks))
                               .number("linearity", s.diffusion_linearity))
      .object("d2min", Json()
                           .number("window", s.window)
                           .number("cutoff", s.cutoff)
                           .integer("windows", count(s.windows))
                           .integer("residuals", count(s.residuals))
                           .integer("skipped", count(s.skipped))
                           .number("mean", s.d2min_mean)
                           .number("median", s.d2min_median)
                           .number("p90", s.d2min_p90)
                           .array("histogram_edges", s.histogram_edges)
                           .array("histogram", s.histogram)
                           .array("r", s.distances)
                           .array("correlation", s.correlation)
                           .object("correlation_length", fit_json(s.correlation_fit)));
}

Json profile_json(const std::string& source, const FlowProfile& flow, double start, double rate) {
  const FlowProfile::Summary p = flow.summary();
  return Json()
      .text("source", source)
      .integer("frames", static_cast<long long>(p.frames))
      .number("from_strain", start)
      .number("shear_rate", rate)
      .integer("bins", static_cast<long long>(p.bins))
      .array("s", p.s)
      .array("v_x", p.v_x)
      .array("solid_fraction", p.solid_fraction)
      .array("sigma_xy", p.sigma_xy)
      .array("sigma_yy", p.sigma_yy)
      .array("local_shear_rate", p.local_shear_rate)
      .object("windows", Json()
                             .array("from_strain", p.window_from)
                             .array("to_strain", p.window_to)
                             .array("localisation", p.window_localisation)
                             .array("loosest_ratio", p.window_loosest_ratio))
      .number("localisation", p.localisation)
      .number("loosest_ratio", p.loosest_ratio)
      .number("banded_fraction", p.banded_fraction)
      .number("fractured_fraction", p.fractured_fraction)
      .text("state", p.state)
      .text("verdict", p.verdict);
}

std::string no_plateau_warning(const std::string& source, const std::string& what,
                               const std::vector<std::string>& names) {
  if (names.empty()) return {};
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return "gs-analyze: warning: " + source + ": " + what + ": the errors of " + list +
         " reached no blocking plateau (the series is correlated over much of the run): read them as lower "
         "bounds; a longer run or more seeds give them (docs/structure.md)\n";
}

Json clusters_json(const std::string& source, const ContactClusters& clusters, const ClusterSummary& s,
                   const VoidRegions* regions, bool labels) {
  const ClusterLifetimes& life = s.lifetime;
  Json out;
  out.text("source", source)
      .text("bond_rule", bond_rule_name(clusters.rule()))
      .number("duration", clusters.rule() == BondRule::lasting ? clusters.min_duration() : NAN)
      .number("from_strain", s.from_strain)
      .number("to_strain", s.to_strain)
      .number("frames", double(s.frames))
      .integer("frames_without_history", static_cast<long long>(s.frames_without_history))
      .object("mass_weighted_size", estimate_json(s.mass_weighted_size))
      .object("largest_fraction", estimate_json(s.largest_fraction))
      .object("clusters_per_frame", estimate_json(s.clusters_per_frame))
      .object("percolating_mass_fraction", estimate_json(s.percolating_mass_fraction))
      .number("percolates_x", s.percolates_x)
      .number("percolates_y", s.percolates_y)
      .object("size_distribution", Json().array("size", s.sizes).array("clusters_per_frame", s.clusters_per_frame_of_size))
      .object("lifetime", Json()
                              .integer("tracked_size", static_cast<long long>(clusters.tracked_size()))
                              .integer("completed", static_cast<long long>(life.completed))
                              .integer("censored", static_cast<long long>(life.censored))
                              .number("mean", life.mean)
                              .number("size_weighted_mean", life.size_weighted_mean)
                              .number("longest", life.longest)
                              .number("survival_per_frame", life.survival_per_frame)
                              .number("frame_interval", s.frame_interval))
      .array("strain", s.strain)
      .array("largest_fraction_per_frame", s.largest_fraction_per_frame)
      .array("mass_weighted_size_per_frame", s.mass_weighted_size_per_frame);
  if (regions) {
    const VoidSummary v = regions->summary();
    out.object("voids", Json()
                            .number("threshold", v.threshold)
                            .object("void_fraction", estimate_json(v.void_fraction))
                            .object("largest_area", estimate_json(v.largest_area))
                            .object("voids_per_frame", estimate_json(v.voids_per_frame))
                            .number("spans_x", v.spans_x)
                            .number("spans_y", v.spans_y)
                            .object("area_distribution",
                                    Json().array("edges", v.area_edges).array("voids_per_frame", v.voids_per_frame_of_area))
                            .array("void_fraction_per_frame", v.void_fraction_per_frame));
  }
  if (labels) {
    auto as_doubles = [](const std::vector<std::uint32_t>& v) {
      std::vector<double> d;
      for (auto x : v) d.push_back(x == UINT32_MAX ? -1.0 : double(x));
      return d;
    };
    std::vector<double> spans;
    for (auto l : clusters.labels()) {
      const auto& c = clusters.components()[l];
      spans.push_back(c.spans_x || c.spans_y ? 1.0 : 0.0);
    }
    Json last;
    last.number("strain", s.to_strain).array("cluster", as_doubles(clusters.labels())).array("cluster_spans", spans);
    if (regions) last.array("void", as_doubles(regions->labels()));
    out.object("last_frame", last);
  }
  return out;
}

Json network_json(const NetworkRun& run, const NetworkAnalysis& analysis, const NetworkAnalysis::Summary& s,
                  bool per_frame) {
  Json parts;
  for (std::size_t k = 0; k < s.part_names.size(); ++k)
    parts.object(s.part_names[k], Json().object("share_of_p", estimate_json(s.share_p[k])).object("share_of_mu", estimate_json(s.share_mu[k])));
  parts.object("kinetic", Json().object("share_of_p", estimate_json(s.kinetic_share_p)).object("share_of_mu", estimate_json(s.kinetic_share_mu)));
  Json out;
  out.text("source", run.source)
      .integer("frames", static_cast<long long>(s.frames))
      .number("from_strain", s.from_strain)
      .number("to_strain", s.to_strain)
      .text("frames_from", run.frames_from)
      .integer("frames_without_contacts", static_cast<long long>(run.frames_without_contacts))
      .text("friction_law", run.friction_law)
      .text("tangential_force", run.normal_only ? "absent" : "present")
      .object("sigma_yy", estimate_json(s.pressure))
      .object("mu", estimate_json(s.mu))
      .object("stress_parts", parts)
      .object("anisotropy", Json()
                                .object("a_c", anisotropy_json(s.a_c, s.theta_c))
                                .object("a_n", anisotropy_json(s.a_n, s.theta_n))
                                .object("a_t", anisotropy_json(s.a_t, s.theta_t))
                                .object("a_l", anisotropy_json(s.a_l, s.theta_l)))
      .object("stress_force_fabric", Json()
                                         .object("mu_sff", estimate_json(s.mu_sff))
                                         .object("error", estimate_json(s.sff_error))
                                         .object("mu_sff_aligned", estimate_json(s.mu_sff_aligned))
                                         .object("aligned_error", estimate_json(s.sff_aligned_error))
                                         .object("contact_q_over_p", estimate_json(s.q_over_p)))
      .object("contacts", Json()
                              .object("tensile_fraction", estimate_json(s.tensile_fraction))
                              .object("strong_fraction", estimate_json(s.strong_fraction))
                              .object("sliding_fraction", estimate_json(s.sliding_fraction))
                              .object("unfrictioned_fraction", estimate_json(s.unfrictioned_fraction))
                              .object("rattler_fraction", estimate_json(s.rattler_fraction))
                              .object("coordination", estimate_json(s.coordination))
                              .object("coordination_without_rattlers", estimate_json(s.coordination_without_rattlers)))
      .object("normal_force_distribution", Json().number("bin", analysis.options().force_bin).array("x", s.force_x).array("density", s.force_density))
      .object("mobilisation_distribution", Json().array("x", s.mobilisation_x).array("density", s.mobilisation_density))
      .object("angular", Json()
                             .array("theta_deg", s.angle_deg)
                             .array("density", s.angle_density)
                             .array("normal_force", s.angle_normal)
                             .array("tangential_force", s.angle_tangential)
                             .array("branch", s.angle_branch))
      .object("pair_correlation", Json().array("r", s.rdf_r).array("g", s.rdf_g));
  if (per_frame) {
    auto column = [&](auto value) {
      std::vector<double> v;
      for (const NetworkFrame& f : analysis.per_frame()) v.push_back(value(f));
      return v;
    };
    out.object("per_frame", Json()
                                .array("strain", column([](const NetworkFrame& f) { return f.strain; }))
                                .array("mu", column([](const NetworkFrame& f) { return f.mu; }))
                                .array("mu_sff", column([](const NetworkFrame& f) { return f.mu_sff; }))
                                .array("a_c", column([](const NetworkFrame& f) { return f.fabric.magnitude(); }))
                                .array("a_n", column([](const NetworkFrame& f) { return f.normal.magnitude(); }))
                                .array("a_t", column([](const NetworkFrame& f) { return f.tangential.magnitude(); }))
                                .array("a_l", column([](const NetworkFrame& f) { return f.branch.magnitude(); })));
  }
  return out;
}

}  // namespace gs::analyze
