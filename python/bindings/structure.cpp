// The Python module's analyses of a flow's structure: profiles and the flow state, clusters and
// voids, the contact network (docs/python.md; docs/structure.md for what they measure).
#include "clusters.hpp"
#include "convert.hpp"
#include "network.hpp"
#include "profile.hpp"
#include "tessellation.hpp"

namespace gs::python {

namespace {

using namespace gs::analyze;

void bind_profile(py::module_& m) {
  py::class_<FlowProfile>(m, "FlowProfile", R"(Profiles across the cell (bins of y/H) of v_x/(shear rate H), nu,
sigma_xy, sigma_yy and the local shear rate, and the flow state: homogeneous, localised or
fractured (gs-analyze profile). accumulate(frame) in order of strain, finish(), then read.)")
      .def(py::init([](double shear_rate, std::size_t bins, double window, double localised_above,
                       double fractured_below) {
             return FlowProfile(shear_rate, FlowProfile::Options{bins, window, localised_above, fractured_below});
           }),
           py::arg("shear_rate"), py::arg("bins") = 0, py::arg("window") = 2.0, py::arg("localised_above") = 0.5,
           py::arg("fractured_below") = 0.6)
      .def("accumulate", &FlowProfile::add, py::arg("frame"))
      .def("finish", [](FlowProfile& p) -> FlowProfile& {
        p.finish();
        return p;
      }, py::return_value_policy::reference_internal)
      .def_property_readonly("frames", &FlowProfile::frames)
      .def_property_readonly("bins", &FlowProfile::bins)
      .def_property_readonly("s", [](const FlowProfile& p) { return to_numpy(p.centres()); })
      .def_property_readonly("v_x", [](const FlowProfile& p) { return to_numpy(p.velocity()); })
      .def_property_readonly("solid_fraction", [](const FlowProfile& p) { return to_numpy(p.solid_fraction()); })
      .def_property_readonly("sigma_xy", [](const FlowProfile& p) { return to_numpy(p.shear_stress()); })
      .def_property_readonly("sigma_yy", [](const FlowProfile& p) { return to_numpy(p.normal_stress()); })
      .def_property_readonly("local_shear_rate", [](const FlowProfile& p) { return to_numpy(p.shear_rate()); })
      .def_property_readonly("localisation", &FlowProfile::localisation)
      .def_property_readonly("loosest_ratio", &FlowProfile::loosest_ratio)
      .def_property_readonly("banded_fraction", &FlowProfile::banded_fraction)
      .def_property_readonly("fractured_fraction", &FlowProfile::fractured_fraction)
      .def_property_readonly("state", &FlowProfile::state)
      .def_property_readonly("verdict", &FlowProfile::verdict)
      .def("summary", [](const FlowProfile& p) {
        const FlowProfile::Summary s = p.summary();
        py::dict d;
        d["frames"] = s.frames;
        d["bins"] = s.bins;
        d["s"] = to_numpy(s.s);
        d["v_x"] = to_numpy(s.v_x);
        d["solid_fraction"] = to_numpy(s.solid_fraction);
        d["sigma_xy"] = to_numpy(s.sigma_xy);
        d["sigma_yy"] = to_numpy(s.sigma_yy);
        d["local_shear_rate"] = to_numpy(s.local_shear_rate);
        d["localisation"] = s.localisation;
        d["loosest_ratio"] = s.loosest_ratio;
        d["banded_fraction"] = s.banded_fraction;
        d["fractured_fraction"] = s.fractured_fraction;
        d["state"] = s.state;
        d["verdict"] = s.verdict;
        return d;
      });
}

py::dict cluster_summary(const ContactClusters& c) {
  const ClusterSummary s = c.summary();
  py::dict life;
  life["completed"] = s.lifetime.completed;
  life["censored"] = s.lifetime.censored;
  life["mean"] = s.lifetime.mean;
  life["size_weighted_mean"] = s.lifetime.size_weighted_mean;
  life["longest"] = s.lifetime.longest;
  life["survival_per_frame"] = s.lifetime.survival_per_frame;
  life["frame_interval"] = s.frame_interval;
  py::dict d;
  d["frames"] = s.frames;
  d["frames_without_history"] = s.frames_without_history;
  d["from_strain"] = s.from_strain;
  d["to_strain"] = s.to_strain;
  d["mass_weighted_size"] = estimate(s.mass_weighted_size);
  d["largest_fraction"] = estimate(s.largest_fraction);
  d["clusters_per_frame"] = estimate(s.clusters_per_frame);
  d["percolating_mass_fraction"] = estimate(s.percolating_mass_fraction);
  d["percolates_x"] = s.percolates_x;
  d["percolates_y"] = s.percolates_y;
  d["size"] = to_numpy(s.sizes);
  d["clusters_per_frame_of_size"] = to_numpy(s.clusters_per_frame_of_size);
  d["lifetime"] = life;
  d["strain"] = to_numpy(s.strain);
  d["mass_weighted_size_per_frame"] = to_numpy(s.mass_weighted_size_per_frame);
  d["largest_fraction_per_frame"] = to_numpy(s.largest_fraction_per_frame);
  return d;
}

py::dict void_summary(const VoidRegions& v) {
  const VoidSummary s = v.summary();
  py::dict d;
  d["threshold"] = s.threshold;
  d["void_fraction"] = estimate(s.void_fraction);
  d["largest_area"] = estimate(s.largest_area);
  d["voids_per_frame"] = estimate(s.voids_per_frame);
  d["spans_x"] = s.spans_x;
  d["spans_y"] = s.spans_y;
  d["area_edges"] = to_numpy(s.area_edges);
  d["voids_per_frame_of_area"] = to_numpy(s.voids_per_frame_of_area);
  d["void_fraction_per_frame"] = to_numpy(s.void_fraction_per_frame);
  return d;
}

void bind_clusters(py::module_& m) {
  py::class_<ContactClusters>(m, "ContactClusters", R"(Clusters of the contact network, frame by frame, with
percolation through the Lees-Edwards cell and lifetimes (gs-analyze clusters). bond: 'contact',
'tensile' (f_n < 0) or 'lasting' (present over `duration` of strain); prime(frame) feeds the
lasting bonds' history before the analysis starts; accumulate(frame) in order; finish().)")
      .def(py::init([](const std::string& bond, double duration, std::size_t tracked_size) {
             return ContactClusters(parse_bond_rule(bond), duration, tracked_size);
           }),
           py::arg("bond") = "contact", py::arg("duration") = 1.0, py::arg("tracked_size") = 10)
      .def("prime", &ContactClusters::prime, py::arg("frame"))
      .def("accumulate", py::overload_cast<const Frame&>(&ContactClusters::add), py::arg("frame"),
           "adds a frame; False when it was not counted (a lasting bond's history is missing)")
      .def("finish", [](ContactClusters& c) -> ContactClusters& {
        c.finish();
        return c;
      }, py::return_value_policy::reference_internal)
      .def_property_readonly("labels", [](const ContactClusters& c) { return to_numpy(c.labels()); },
                             "the cluster of each grain in the last frame")
      .def("summary", &cluster_summary);

  py::class_<VoidRegions>(m, "VoidRegions", R"(Voids: connected regions of power cells with nu_i below the
threshold, joined across shared edges and the cell's boundaries (gs-analyze clusters).)")
      .def(py::init<double>(), py::arg("threshold") = 0.5)
      .def("accumulate", py::overload_cast<const Frame&, const RadicalTessellation&>(&VoidRegions::add), py::arg("frame"),
           py::arg("tessellation"), "adds a frame's voids; the tessellation must be of that frame")
      .def_property_readonly("labels", [](const VoidRegions& v) { return to_numpy(v.labels()); })
      .def("summary", &void_summary);
}

py::dict network_summary(const NetworkAnalysis& a) {
  const NetworkAnalysis::Summary s = a.summary();
  py::dict parts;
  for (std::size_t k = 0; k < s.part_names.size(); ++k) {
    py::dict part;
    part["share_of_p"] = estimate(s.share_p[k]);
    part["share_of_mu"] = estimate(s.share_mu[k]);
    parts[py::str(s.part_names[k])] = part;
  }
  py::dict kinetic;
  kinetic["share_of_p"] = estimate(s.kinetic_share_p);
  kinetic["share_of_mu"] = estimate(s.kinetic_share_mu);
  parts["kinetic"] = kinetic;
  auto anisotropy = [](const Estimate& e, double direction) {
    py::dict d = estimate(e);
    d["direction_deg"] = direction;
    return d;
  };
  py::dict an;
  an["a_c"] = anisotropy(s.a_c, s.theta_c);
  an["a_n"] = anisotropy(s.a_n, s.theta_n);
  an["a_t"] = anisotropy(s.a_t, s.theta_t);
  an["a_l"] = anisotropy(s.a_l, s.theta_l);
  py::dict sff;
  sff["mu_sff"] = estimate(s.mu_sff);
  sff["error"] = estimate(s.sff_error);
  sff["mu_sff_aligned"] = estimate(s.mu_sff_aligned);
  sff["aligned_error"] = estimate(s.sff_aligned_error);
  sff["contact_q_over_p"] = estimate(s.q_over_p);
  py::dict contacts;
  contacts["tensile_fraction"] = estimate(s.tensile_fraction);
  contacts["strong_fraction"] = estimate(s.strong_fraction);
  contacts["sliding_fraction"] = estimate(s.sliding_fraction);
  contacts["unfrictioned_fraction"] = estimate(s.unfrictioned_fraction);
  contacts["rattler_fraction"] = estimate(s.rattler_fraction);
  contacts["coordination"] = estimate(s.coordination);
  contacts["coordination_without_rattlers"] = estimate(s.coordination_without_rattlers);
  py::dict d;
  d["frames"] = s.frames;
  d["from_strain"] = s.from_strain;
  d["to_strain"] = s.to_strain;
  d["sigma_yy"] = estimate(s.pressure);
  d["mu"] = estimate(s.mu);
  d["stress_parts"] = parts;
  d["anisotropy"] = an;
  d["stress_force_fabric"] = sff;
  d["contacts"] = contacts;
  d["normal_force_x"] = to_numpy(s.force_x);
  d["normal_force_density"] = to_numpy(s.force_density);
  d["mobilisation_x"] = to_numpy(s.mobilisation_x);
  d["mobilisation_density"] = to_numpy(s.mobilisation_density);
  d["theta_deg"] = to_numpy(s.angle_deg);
  d["angle_density"] = to_numpy(s.angle_density);
  d["r"] = to_numpy(s.rdf_r);
  d["g"] = to_numpy(s.rdf_g);
  return d;
}

void bind_network(py::module_& m) {
  py::class_<NetworkAnalysis>(m, "NetworkAnalysis", R"(The contact network behind the stress (gs-analyze network):
the stress split into kinetic, normal and tangential, compressive and tensile, strong and weak
parts; fabric and force anisotropies with the stress-force-fabric estimate of mu*; P(f_n),
friction mobilisation, rattlers, g(r). friction and stiffness (k_n/P) set the mobilisation's
limit: coulomb_limit 'elastic' (k_n h) or 'total' (max(f_n, 0)); NaN leaves it unmeasured.)")
      .def(py::init([](double shear_rate, double friction, double stiffness, const std::string& coulomb_limit,
                       std::size_t angle_bins, double force_bin, std::size_t mobilisation_bins, double rdf_bin,
                       double rdf_max) {
             if (coulomb_limit != "elastic" && coulomb_limit != "total")
               throw py::value_error("coulomb_limit must be 'elastic' or 'total'; got '" + coulomb_limit + "'");
             NetworkAnalysis::Options o;
             o.angle_bins = angle_bins;
             o.force_bin = force_bin;
             o.mobilisation_bins = mobilisation_bins;
             o.rdf_bin = rdf_bin;
             o.rdf_max = rdf_max;
             return NetworkAnalysis(shear_rate, FrictionLimit{friction, stiffness, coulomb_limit == "total"}, o);
           }),
           py::arg("shear_rate"), py::arg("friction") = NAN, py::arg("stiffness") = NAN,
           py::arg("coulomb_limit") = "elastic", py::arg("angle_bins") = 18, py::arg("force_bin") = 0.1,
           py::arg("mobilisation_bins") = 20, py::arg("rdf_bin") = 0.05, py::arg("rdf_max") = 5.0)
      .def(
          "accumulate",
          [](NetworkAnalysis& a, const Frame& f, bool pair_correlation) { a.add(a.measure(f, pair_correlation)); },
          py::arg("frame"), py::arg("pair_correlation") = true, "adds a frame (with contacts), with g(r) when asked")
      .def_property_readonly("frames", &NetworkAnalysis::frames)
      .def_property_readonly("mu_per_frame", [](const NetworkAnalysis& a) {
        std::vector<double> v;
        for (const NetworkFrame& f : a.per_frame()) v.push_back(f.mu);
        return to_numpy(v);
      })
      .def("summary", &network_summary);
}

}  // namespace

void bind_structure(py::module_& m) {
  bind_profile(m);
  bind_clusters(m);
  bind_network(m);
}

}  // namespace gs::python
