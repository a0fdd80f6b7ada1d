// The Python module's analyses of the local solid fraction and of the contacts' persistence, the
// steady-state rheology and the laws (docs/python.md). Each is the analysis of analyze/analyses
// as gs-analyze runs it: a constructor that validates, compute or accumulate, then arrays.
#include <memory>

#include "convert.hpp"
#include "correlation.hpp"
#include "error.hpp"
#include "frame_observables.hpp"
#include "fields.hpp"
#include "laws.hpp"
#include "motion.hpp"
#include "persistence.hpp"
#include "rheology.hpp"
#include "run_parameters.hpp"
#include "statistics.hpp"
#include "tessellation.hpp"

namespace gs::python {

namespace {

using namespace gs::analyze;

void bind_tessellation(py::module_& m) {
  py::class_<RadicalTessellation>(m, "RadicalTessellation", R"(The radical (power) tessellation of a frame
with CGAL, periodic under the Lees-Edwards shift (docs/structure.md): cell areas, local solid
fractions nu_i = pi r_i^2 / A_i (0 for hidden grains), the areas' sum checked against L H.
margin 0 is automatic (widened until every cell is verified).)")
      .def(py::init<double>(), py::arg("margin") = 0.0)
      .def(
          "compute", [](RadicalTessellation& t, const Frame& f) -> RadicalTessellation& {
            t.compute(f);
            return t;
          },
          py::arg("frame"), py::return_value_policy::reference_internal)
      .def_property_readonly("areas", [](const RadicalTessellation& t) { return to_numpy(t.areas()); })
      .def_property_readonly("solid_fractions", [](const RadicalTessellation& t) { return to_numpy(t.solid_fractions()); })
      .def_property_readonly("hidden_count", &RadicalTessellation::hidden_count)
      .def_property_readonly("area_error", &RadicalTessellation::area_error)
      .def_property_readonly("used_margin", &RadicalTessellation::used_margin)
      .def("locate", [](const RadicalTessellation& t, double x, double y) { return t.locate({x, y}); }, py::arg("x"),
           py::arg("y"), "the grain whose cell holds the point (x, y) of the primary cell");

  py::class_<TessellationStatistics>(m, "TessellationStatistics",
                                     "gs-analyze tessellate's figures over frames: add(tessellation) per frame, then summary()")
      .def(py::init<double>(), py::arg("margin") = 0.0)
      .def("add", [](TessellationStatistics& s, const RadicalTessellation& t) { s.add(tessellated_frame(t)); })
      .def_property_readonly("frames", &TessellationStatistics::frames)
      .def("summary", [](const TessellationStatistics& s) {
        const TessellationSummary t = s.summary();
        py::dict d;
        d["frames"] = t.frames;
        d["hidden_grains"] = t.hidden_grains;
        d["max_area_error"] = t.max_area_error;
        d["mean_local_solid_fraction"] = t.mean_local_solid_fraction;
        d["min_local_solid_fraction"] = t.min_local_solid_fraction;
        d["max_local_solid_fraction"] = t.max_local_solid_fraction;
        d["margin"] = t.margin;
        return d;
      });
}

/// LocalSolidFractionCorrelation with its own tessellation, frames one after another.
class Correlation {
 public:
  /// spacing NaN: the method's default, as the command takes it.
  Correlation(const std::string& method, double spacing, double max_radius, double margin)
      : m_correlation(LocalSolidFractionCorrelation::parse_method(method),
                      std::isnan(spacing) ? LocalSolidFractionCorrelation::default_spacing(
                                                LocalSolidFractionCorrelation::parse_method(method))
                                          : spacing,
                      max_radius),
        m_tessellation(margin) {}
  void accumulate(const Frame& frame) {
    m_correlation.add(m_correlation.terms(frame, [&]() -> const RadicalTessellation& {
      m_tessellation.compute(frame);
      return m_tessellation;
    }), frame.strain);
  }
  LocalSolidFractionCorrelation::Summary summary(double fit_min) const { return m_correlation.summary(fit_min); }
  std::size_t frames() const { return m_correlation.frames(); }

 private:
  LocalSolidFractionCorrelation m_correlation;
  RadicalTessellation m_tessellation;
};

void bind_correlation(py::module_& m) {
  py::class_<Correlation>(m, "Correlation", R"(The autocorrelation F(R) of the local solid fraction field,
frame-averaged and radially averaged (gs-analyze correlate): method 'fft' or 'direct' on a grid
of the given spacing (default d/4), or 'grains' over grain pairs (spacing: the distance bin, default
d/10), the command's defaults; nu_i from a
frame's own local_solid_fraction when it has one, else from its tessellation.)")
      .def(py::init<const std::string&, double, double, double>(), py::arg("method") = "fft", py::arg("spacing") = NAN,
           py::arg("max_radius") = 10.0, py::arg("margin") = 0.0)
      .def("accumulate", &Correlation::accumulate, py::arg("frame"))
      .def_property_readonly("frames", &Correlation::frames)
      .def(
          "summary",
          [](const Correlation& c, double fit_min) {
            const auto s = c.summary(fit_min);
            py::dict d;
            d["frames"] = s.frames;
            d["from_strain"] = s.from_strain;
            d["to_strain"] = s.to_strain;
            d["method"] = LocalSolidFractionCorrelation::method_name(s.method);
            d["spacing"] = s.spacing;
            d["R"] = to_numpy(s.radii);
            d["F"] = to_numpy(s.values);
            d["anisotropy"] = s.anisotropy;
            d["correlation_length"] = fit(s.fit);
            return d;
          },
          py::arg("fit_min") = -1.0, "F(R) and its fit A exp(-R/L_c) from fit_min (< 0: the command's default)");
}

void bind_persistence(py::module_& m) {
  py::class_<ContactPersistence>(m, "ContactPersistence", R"(Contact persistence P(D), D = shear rate x T,
averaged over time origins (gs-analyze persistence): accumulate(frame) in order, compute(),
then the arrays and summary(floor) with D_p.)")
      .def(py::init<std::size_t>(), py::arg("max_lag") = 0)
      .def("accumulate", &ContactPersistence::add, py::arg("frame"))
      .def("compute", [](ContactPersistence& p) -> ContactPersistence& {
        p.compute();
        return p;
      }, py::return_value_policy::reference_internal)
      .def_property_readonly("frames", &ContactPersistence::frames)
      .def_property_readonly("strain_lags", [](const ContactPersistence& p) { return to_numpy(p.strain_lags()); })
      .def_property_readonly("time_lags", [](const ContactPersistence& p) { return to_numpy(p.time_lags()); })
      .def_property_readonly("values", [](const ContactPersistence& p) { return to_numpy(p.values()); })
      .def_property_readonly("too_coarse", &ContactPersistence::too_coarse,
                             "frames further apart than the 0.1 of strain P(D) needs (D_p biased upwards)")
      .def(
          "summary",
          [](const ContactPersistence& p, double floor) {
            const auto s = p.summary(floor);
            py::dict d;
            d["frames"] = s.frames;
            d["from_strain"] = s.from_strain;
            d["T"] = to_numpy(s.time_lags);
            d["D"] = to_numpy(s.strain_lags);
            d["P"] = to_numpy(s.values);
            d["persistence_strain"] = fit(s.fit);
            d["too_coarse"] = s.too_coarse;
            return d;
          },
          py::arg("floor") = 0.05);
}

std::vector<Observables> observables_from(const py::dict& o) {
  for (const char* key : {"step", "time", "strain", "stress", "pressure", "solid_fraction", "coordination"})
    if (!o.contains(key)) throw py::value_error(std::string("observables: no '") + key + "' array");
  const auto strain = to_vector<double>(o["strain"].cast<Doubles>(), "observables['strain']");
  const auto n = static_cast<py::ssize_t>(strain.size());
  const auto step = to_vector<std::int64_t>(o["step"].cast<py::array_t<std::int64_t, py::array::forcecast>>(), "observables['step']", n);
  const auto time = to_vector<double>(o["time"].cast<Doubles>(), "observables['time']", n);
  const auto pressure = to_vector<double>(o["pressure"].cast<Doubles>(), "observables['pressure']", n);
  const auto nu = to_vector<double>(o["solid_fraction"].cast<Doubles>(), "observables['solid_fraction']", n);
  const auto z = to_vector<double>(o["coordination"].cast<Doubles>(), "observables['coordination']", n);
  const Doubles stress = o["stress"].cast<Doubles>();
  if (stress.ndim() != 2 || stress.shape(0) != n || stress.shape(1) != 4)
    throw py::value_error("observables['stress'] must be an array of shape (n, 4)");
  auto s = stress.unchecked<2>();
  std::vector<Observables> out(strain.size());
  for (py::ssize_t k = 0; k < n; ++k) {
    Observables& x = out[k];
    x.step = step[k];
    x.time = time[k];
    x.strain = strain[k];
    for (int c = 0; c < 4; ++c) x.stress[c] = s(k, c);
    x.pressure = pressure[k];
    x.solid_fraction = nu[k];
    x.coordination = z[k];
  }
  return out;
}

py::dict rheology_dict(const Rheology& r) {
  py::dict d;
  d["inertial_number"] = r.inertial_number;
  d["measured_inertial_number"] = r.measured_inertial_number;
  d["cohesion_number"] = r.cohesion_number;
  d["steady_from_strain"] = r.steady_strain;
  d["samples"] = r.samples;
  d["steady_samples"] = r.steady_samples;
  d["solid_fraction"] = estimate(r.solid_fraction);
  d["sigma_yy"] = estimate(r.pressure);
  d["shear_stress"] = estimate(r.shear_stress);
  d["effective_friction"] = estimate(r.friction);
  d["coordination"] = estimate(r.coordination);
  d["steady"] = r.steady;
  d["verdict"] = r.verdict;
  d["flow_state"] = r.flow_state;
  d["law_point"] = r.law_point();
  return d;
}

void bind_rheology(py::module_& m) {
  py::class_<Rheology>(m, "Rheology", R"(The steady-state rheology of a run (gs-analyze rheology): from its
observable samples (Run.observables()) at imposed I and eta, where the steady state starts, the
block averages of nu, sigma_yy, S = -sigma_xy, mu* = <S>/<P> (a ratio of means) and z over it,
and the verdict.)")
      .def(py::init([](const py::dict& observables, double inertial_number, double cohesion_number) {
             return steady_rheology(observables_from(observables), inertial_number, cohesion_number);
           }),
           py::arg("observables"), py::arg("inertial_number"), py::arg("cohesion_number"))
      .def_readonly("steady_strain", &Rheology::steady_strain)
      .def_readonly("steady", &Rheology::steady)
      .def_readonly("verdict", &Rheology::verdict)
      .def_property_readonly("effective_friction", [](const Rheology& r) { return estimate(r.friction); })
      .def_property_readonly("solid_fraction", [](const Rheology& r) { return estimate(r.solid_fraction); })
      .def("take_flow", &Rheology::take_flow, py::arg("profile"), "the flow state of the profile of its steady frames")
      .def("summary", &rheology_dict);

  m.def(
      "fit_laws",
      [](const std::vector<Rheology>& runs, double max_chi2) {
        py::list out;
        for (const LawFit& f : fit_laws(runs, max_chi2)) {
          py::dict d;
          d["cohesion_number"] = f.cohesion_number;
          d["runs"] = f.runs;
          d["fitted_runs"] = f.points;
          d["nu_max"] = f.dilatancy.intercept;
          d["nu_max_error"] = f.dilatancy.intercept_error;
          d["a"] = -f.dilatancy.slope;
          d["a_error"] = f.dilatancy.slope_error;
          d["dilatancy_reduced_chi2"] = f.dilatancy.reduced_chi2;
          d["dilatancy_verdict"] = f.dilatancy_verdict;
          d["mu_min"] = f.friction.intercept;
          d["mu_min_error"] = f.friction.intercept_error;
          d["b"] = f.friction.slope;
          d["b_error"] = f.friction.slope_error;
          d["friction_reduced_chi2"] = f.friction.reduced_chi2;
          d["friction_verdict"] = f.friction_verdict;
          out.append(d);
        }
        return out;
      },
      py::arg("runs"), py::arg("max_chi2") = 4.0,
      "nu = nu_max - a I and mu* = mu*_min + b I for each eta over the runs that are law points (gs-analyze laws)");

  m.def(
      "block_average",
      [](const Doubles& series) { return estimate(block_average(to_vector<double>(series, "series"))); },
      py::arg("series"),
      "mean and standard error of a correlated series by blocking (Flyvbjerg & Petersen 1989), as every "
      "analysis estimates its errors");
  m.def("damping_ratio", &damping_ratio, py::arg("restitution"),
        "zeta = -ln e / sqrt(pi^2 + ln^2 e) of the spring-dashpot whose binary collision has restitution e");
  m.def(
      "frame_observables",
      [](const Frame& f, double shear_rate) {
        const Observables o = frame_observables(f, shear_rate);
        py::dict d;
        d["stress"] = to_numpy(std::vector<double>(o.stress, o.stress + 4));
        d["pressure"] = o.pressure;
        d["solid_fraction"] = o.solid_fraction;
        d["coordination"] = o.coordination;
        d["kinetic_energy"] = o.kinetic_energy;
        return d;
      },
      py::arg("frame"), py::arg("shear_rate"),
      "sigma (xx, xy, yx, yy), P, nu, z and E_k of a frame from its grains and contacts, as gs-sim writes them");
}

}  // namespace

/// gs-analyze motion as one object: the frames' unwrapped centres and the analysis over them.
struct MotionAnalysis {
  UnwrappedFrames frames;
  GrainMotion motion;
};

py::dict motion_summary(const GrainMotion::Summary& s) {
  py::dict d;
  d["frames"] = s.frames;
  d["grains"] = s.grains;
  d["from_strain"] = s.from_strain;
  d["frame_interval"] = s.frame_interval;
  d["affine_flow"] = s.flow;
  d["image_counts_reconstructed"] = s.reconstructed;
  d["largest_step"] = s.largest_step;
  d["strain_lag"] = to_numpy(s.lags);
  d["msd_y"] = to_numpy(s.msd_y);
  d["msd_x"] = to_numpy(s.msd_x);
  py::dict diffusion;
  diffusion["D_yy"] = s.diffusion;
  diffusion["error"] = s.diffusion_error;
  diffusion["fit_from"] = s.fit_from;
  diffusion["fit_to"] = s.fit_to;
  diffusion["lags"] = s.fit_lags;
  diffusion["origins"] = s.origins;
  diffusion["blocks"] = s.diffusion_blocks;
  diffusion["linearity"] = s.diffusion_linearity;
  d["diffusion"] = diffusion;
  py::dict q;
  q["window"] = s.window;
  q["cutoff"] = s.cutoff;
  q["windows"] = s.windows;
  q["residuals"] = s.residuals;
  q["skipped"] = s.skipped;
  q["mean"] = s.d2min_mean;
  q["median"] = s.d2min_median;
  q["p90"] = s.d2min_p90;
  q["histogram_edges"] = to_numpy(s.histogram_edges);
  q["histogram"] = to_numpy(s.histogram);
  q["r"] = to_numpy(s.distances);
  q["correlation"] = to_numpy(s.correlation);
  q["correlation_length"] = fit(s.correlation_fit);
  d["d2min"] = q;
  return d;
}

void bind_motion(py::module_& m) {
  py::class_<MotionAnalysis>(m, "Motion", R"(How grains move (gs-analyze motion, docs/motion.md): accumulate(frame) in
increasing strain, compute(), then summary() (MSD, D_yy, D2min as the command's JSON) and
d2min(window) (every grain's D2min of a window, NaN where it has none).)")
      .def(py::init([](const std::string& affine, double max_lag, double fit_from, double fit_to, double origin_every,
                       double window, double cutoff, double reach, double bin) {
             GrainMotion::Options o;
             o.flow = parse_affine_flow(affine);
             o.max_lag = max_lag;
             o.fit_from = fit_from;
             o.fit_to = fit_to;
             o.origin_every = origin_every;
             o.window = window;
             o.cutoff = cutoff;
             o.reach = reach;
             o.bin = bin;
             return MotionAnalysis{UnwrappedFrames{}, GrainMotion(o)};
           }),
           py::arg("affine") = "imposed", py::arg("max_lag") = 5.0, py::arg("fit_from") = 1.0, py::arg("fit_to") = 5.0,
           py::arg("origin_every") = 0.0, py::arg("window") = 0.1, py::arg("cutoff") = 2.5, py::arg("reach") = 10.0,
           py::arg("bin") = 0.25)
      .def("accumulate", [](MotionAnalysis& a, const Frame& f) { a.frames.add(f); }, py::arg("frame"))
      .def("compute", [](MotionAnalysis& a) -> MotionAnalysis& {
        a.motion.compute(a.frames);
        return a;
      }, py::return_value_policy::reference_internal)
      .def("summary", [](const MotionAnalysis& a) { return motion_summary(a.motion.summary()); })
      .def_property_readonly("windows", [](const MotionAnalysis& a) { return a.motion.window_residuals().size(); })
      .def("d2min", [](const MotionAnalysis& a, std::size_t w) {
        if (w >= a.motion.window_residuals().size())
          throw py::index_error("window " + std::to_string(w) + " of " + std::to_string(a.motion.window_residuals().size()));
        std::vector<double> v;
        for (const auto& r : a.motion.window_residuals()[w]) v.push_back(r.d2min);
        return to_numpy(v);
      }, py::arg("window"));
}

/// A map [ny][nx] of the node values (row-major, node b * nx + a).
py::array_t<double> map_of(const CoarseGrainedFields::Maps& m, const std::vector<double>& v) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.ny), static_cast<py::ssize_t>(m.nx)});
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

void bind_fields(py::module_& m) {
  py::class_<CoarseGrainedFields>(m, "Fields", R"(Coarse-grained maps (gs-analyze fields, docs/fields.md):
accumulate(frame) for each frame, finish(), then maps() (a dict of [ny][nx] arrays: solid_fraction,
density, velocity_x, velocity_y, and the kinetic_stress and contact_stress components xx, xy, yx, yy),
integrating to the cell's totals to round-off.)")
      .def(py::init([](double shear_rate, const std::string& kernel, double width, double spacing) {
             CoarseGrainedFields::Options o;
             o.kernel = parse_kernel(kernel);
             o.width = width;
             o.spacing = spacing;
             return CoarseGrainedFields(shear_rate, o);
           }),
           py::arg("shear_rate"), py::arg("kernel") = "gaussian", py::arg("width") = 1.0, py::arg("spacing") = 0.0)
      .def("accumulate", &CoarseGrainedFields::add, py::arg("frame"))
      .def("finish", [](CoarseGrainedFields& f) -> CoarseGrainedFields& {
        f.finish();
        return f;
      }, py::return_value_policy::reference_internal)
      .def_property_readonly("too_coarse", &CoarseGrainedFields::too_coarse)
      .def("maps", [](const CoarseGrainedFields& f) {
        const auto& m = f.maps();
        py::dict d;
        d["frames"] = m.frames;
        d["nx"] = m.nx;
        d["ny"] = m.ny;
        d["length"] = m.length;
        d["mean_height"] = m.height;
        d["kernel"] = m.kernel;
        d["width"] = m.width;
        d["spacing"] = m.spacing;
        d["integral_error"] = m.integral_error;
        d["solid_fraction"] = map_of(m, m.solid_fraction);
        d["density"] = map_of(m, m.density);
        d["velocity_x"] = map_of(m, m.velocity_x);
        d["velocity_y"] = map_of(m, m.velocity_y);
        const char* names[4] = {"xx", "xy", "yx", "yy"};
        for (int q = 0; q < 4; ++q) {
          d[(std::string("kinetic_stress_") + names[q]).c_str()] = map_of(m, m.kinetic_stress[q]);
          d[(std::string("contact_stress_") + names[q]).c_str()] = map_of(m, m.contact_stress[q]);
        }
        return d;
      });
}

void bind_analyses(py::module_& m) {
  bind_fields(m);
  bind_motion(m);
  bind_tessellation(m);
  bind_correlation(m);
  bind_persistence(m);
  bind_rheology(m);
}

}  // namespace gs::python
