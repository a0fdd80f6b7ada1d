// The Python module's data: the Lees–Edwards Box, a Frame and its contacts as numpy arrays, a
// Run opened once (docs/python.md).
#include <cmath>
#include <numbers>
#include <optional>

#include "convert.hpp"
#include "error.hpp"
#include "run.hpp"

namespace gs::python {

namespace {

using Ints = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
using Indices = py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>;

/// Applies f to each row of an (n, 2) array of points, returning the (n, 2) results.
template <class F>
py::array_t<double> map_points(const Doubles& points, const char* what, F f) {
  std::vector<Vec2> p = to_points(points, what);
  for (Vec2& r : p) r = f(r);
  return to_numpy(p);
}

void bind_box(py::module_& m) {
  py::class_<Box>(m, "Box", R"(The Lees–Edwards cell (docs/notation.md): x in [0, L), y in [0, H), lattice
vectors a = (L, 0) and b = (delta, H); a grain leaving through the top re-enters at the bottom
shifted by -delta in x. The one place that knows periodicity: use its minimum_image, wrap and
images rather than a local rule.)")
      .def(py::init<double, double, double>(), py::arg("length"), py::arg("height"), py::arg("offset") = 0.0)
      .def_property_readonly("length", &Box::length)
      .def_property_readonly("height", &Box::height)
      .def_property_readonly("offset", &Box::offset, "delta, the Lees-Edwards offset, in [-L/2, L/2)")
      .def_property_readonly("area", &Box::area)
      .def(
          "minimum_image",
          [](const Box& b, const Doubles& dr) { return map_points(dr, "dr", [&](Vec2 v) { return b.minimum_image(v); }); },
          py::arg("dr"), "minimum images of separations (n, 2): y reduced first, then x with the delta shift")
      .def(
          "wrap",
          [](const Box& b, const Doubles& r) {
            std::vector<Vec2> p = to_points(r, "r");
            py::array_t<int> crossings({static_cast<py::ssize_t>(p.size()), py::ssize_t(2)});
            auto c = crossings.mutable_unchecked<2>();
            for (std::size_t k = 0; k < p.size(); ++k) {
              const Crossings x = b.wrap(p[k]);
              c(k, 0) = x.x;
              c(k, 1) = x.y;
            }
            return py::make_tuple(to_numpy(p), crossings);
          },
          py::arg("r"), "points (n, 2) into the primary cell, and the boundaries each crossed (x, y)")
      .def(
          "to_fractional",
          [](const Box& b, const Doubles& r) { return map_points(r, "r", [&](Vec2 v) { return b.to_fractional(v); }); },
          py::arg("r"), "fractional (sheared) coordinates s with r = s_x a + s_y b")
      .def(
          "from_fractional",
          [](const Box& b, const Doubles& s) { return map_points(s, "s", [&](Vec2 v) { return b.from_fractional(v); }); },
          py::arg("s"))
      .def(
          "image",
          [](const Box& b, const Doubles& r, int col, int row) {
            return map_points(r, "r", [&](Vec2 v) { return b.image(v, ImageShift{col, row}); });
          },
          py::arg("r"), py::arg("col"), py::arg("row"), "the images r + col a + row b")
      .def(
          "in_parallelogram",
          [](const Box& b, const Doubles& r) { return map_points(r, "r", [&](Vec2 v) { return b.in_parallelogram(v); }); },
          py::arg("r"), "images inside the parallelogram spanned by a and b (as LAMMPS and OVITO draw the cell)")
      .def("__repr__", [](const Box& b) {
        return "Box(length=" + show(b.length()) + ", height=" + show(b.height()) + ", offset=" + show(b.offset()) + ")";
      });
}

py::dict contacts_dict(const ContactList& c) {
  py::dict d;
  d["i"] = to_numpy(c.i);
  d["j"] = to_numpy(c.j);
  d["normal_force"] = to_numpy(c.normal_force);
  d["tangential_force"] = to_numpy(c.tangential_force);
  d["overlap"] = to_numpy(c.overlap);
  return d;
}

ContactList contacts_from(const py::dict& d) {
  ContactList c;
  for (const char* key : {"i", "j", "normal_force", "tangential_force", "overlap"})
    if (!d.contains(key)) throw py::value_error(std::string("contacts: no '") + key + "' array");
  c.i = to_vector<std::uint32_t>(d["i"].cast<Indices>(), "contacts['i']");
  const auto n = static_cast<py::ssize_t>(c.i.size());
  c.j = to_vector<std::uint32_t>(d["j"].cast<Indices>(), "contacts['j']", n);
  c.normal_force = to_vector<double>(d["normal_force"].cast<Doubles>(), "contacts['normal_force']", n);
  c.tangential_force = to_vector<double>(d["tangential_force"].cast<Doubles>(), "contacts['tangential_force']", n);
  c.overlap = to_vector<double>(d["overlap"].cast<Doubles>(), "contacts['overlap']", n);
  return c;
}

/// A frame from the user's arrays: radii required; masses default to disks of one density with
/// mean mass 1 (docs/notation.md), velocities to 0, ids to 0..N-1. Validated (Frame::validate).
Frame make_frame(const Box& box, const Doubles& position, const Doubles& radius, const py::object& mass,
                 const py::object& velocity, const py::object& angular_velocity, const py::object& id,
                 const py::object& contacts, const py::object& local_solid_fraction, std::int64_t step,
                 double time, double strain) {
  Frame f;
  f.box = box;
  f.step = step;
  f.time = time;
  f.strain = strain;
  f.position = to_points(position, "position");
  const auto n = static_cast<py::ssize_t>(f.position.size());
  f.radius = to_vector<double>(radius, "radius", n);
  if (mass.is_none()) {
    double mean_square = 0.0;
    for (double r : f.radius) mean_square += r * r / double(n);
    for (double r : f.radius) f.mass.push_back(r * r / mean_square);
  } else {
    f.mass = to_vector<double>(mass.cast<Doubles>(), "mass", n);
  }
  f.velocity = velocity.is_none() ? std::vector<Vec2>(f.position.size()) : to_points(velocity.cast<Doubles>(), "velocity");
  f.angular_velocity = angular_velocity.is_none() ? std::vector<double>(f.position.size(), 0.0)
                                                  : to_vector<double>(angular_velocity.cast<Doubles>(), "angular_velocity", n);
  if (id.is_none()) {
    for (py::ssize_t k = 0; k < n; ++k) f.id.push_back(k);
  } else {
    f.id = to_vector<std::int64_t>(id.cast<Ints>(), "id", n);
  }
  if (!contacts.is_none()) f.contacts = contacts_from(contacts.cast<py::dict>());
  if (!local_solid_fraction.is_none())
    f.local_solid_fraction = to_vector<double>(local_solid_fraction.cast<Doubles>(), "local_solid_fraction", n);
  f.validate();
  return f;
}

void bind_frame(py::module_& m) {
  py::class_<Frame>(m, "Frame", R"(One configuration of N grains in a Lees–Edwards box (docs/trajectory-format.md):
arrays of positions (N, 2) inside the primary cell, velocities, angular velocities, radii,
masses, ids, and the contacts (i < j indices, f_n, f_t, overlap h). Arrays are copies.)")
      .def(py::init(&make_frame), py::arg("box"), py::arg("position"), py::arg("radius"), py::arg("mass") = py::none(),
           py::arg("velocity") = py::none(), py::arg("angular_velocity") = py::none(), py::arg("id") = py::none(),
           py::arg("contacts") = py::none(), py::arg("local_solid_fraction") = py::none(), py::arg("step") = 0,
           py::arg("time") = 0.0, py::arg("strain") = 0.0)
      .def_readonly("step", &Frame::step)
      .def_readonly("time", &Frame::time)
      .def_readonly("strain", &Frame::strain)
      .def_readonly("box", &Frame::box)
      .def("__len__", &Frame::size)
      .def_property_readonly("position", [](const Frame& f) { return to_numpy(f.position); })
      .def_property_readonly("velocity", [](const Frame& f) { return to_numpy(f.velocity); })
      .def_property_readonly("angular_velocity", [](const Frame& f) { return to_numpy(f.angular_velocity); })
      .def_property_readonly("radius", [](const Frame& f) { return to_numpy(f.radius); })
      .def_property_readonly("mass", [](const Frame& f) { return to_numpy(f.mass); })
      .def_property_readonly("id", [](const Frame& f) { return to_numpy(f.id); })
      .def_property_readonly("contacts", [](const Frame& f) { return contacts_dict(f.contacts); })
      .def_property_readonly("local_solid_fraction", [](const Frame& f) -> py::object {
        if (f.local_solid_fraction.empty()) return py::none();
        return to_numpy(f.local_solid_fraction);
      })
      .def_property_readonly("image", [](const Frame& f) -> py::object {
        // (N, 2) image counts, docs/trajectory-format.md "Image counts"; None when not tracked.
        if (f.image.empty()) return py::none();
        py::array_t<std::int64_t> out({static_cast<py::ssize_t>(f.size()), py::ssize_t{2}});
        auto view = out.mutable_unchecked<2>();
        for (std::size_t k = 0; k < f.size(); ++k) {
          view(k, 0) = f.image[k].x;
          view(k, 1) = f.image[k].y;
        }
        return out;
      })
      .def_property_readonly("unwrapped", [](const Frame& f) -> py::object {
        // (N, 2) unwrapped centres r + i_x a + i_y b; None without image counts.
        if (f.image.empty()) return py::none();
        std::vector<Vec2> u(f.size());
        for (std::size_t k = 0; k < f.size(); ++k) u[k] = f.unwrapped(k);
        return to_numpy(u);
      })
      .def("__repr__", [](const Frame& f) {
        return "Frame(step=" + std::to_string(f.step) + ", strain=" + brief(f.strain) + ", grains=" +
               std::to_string(f.size()) + ", contacts=" + std::to_string(f.contacts.size()) + ")";
      });
}

py::dict observables_dict(const std::vector<Observables>& o) {
  std::vector<std::int64_t> step;
  std::vector<double> time, strain, stress, pressure, nu, height, z, ek;
  for (const Observables& s : o) {
    step.push_back(s.step);
    time.push_back(s.time);
    strain.push_back(s.strain);
    stress.insert(stress.end(), s.stress, s.stress + 4);
    pressure.push_back(s.pressure);
    nu.push_back(s.solid_fraction);
    height.push_back(s.height);
    z.push_back(s.coordination);
    ek.push_back(s.kinetic_energy);
  }
  py::dict d;
  d["step"] = to_numpy(step);
  d["time"] = to_numpy(time);
  d["strain"] = to_numpy(strain);
  d["stress"] = to_numpy(stress).attr("reshape")(static_cast<py::ssize_t>(o.size()), 4);
  d["pressure"] = to_numpy(pressure);
  d["solid_fraction"] = to_numpy(nu);
  d["height"] = to_numpy(height);
  d["coordination"] = to_numpy(z);
  d["kinetic_energy"] = to_numpy(ek);
  return d;
}

/// The frames of a run from a strain as an input iterator (Run::next_frame), for
/// py::make_iterator: begin() holds the first frame, the end has no run.
struct FrameIterator {
  Run* run = nullptr;
  double from = 0.0;
  std::optional<Frame> current;
  static FrameIterator begin(Run& r, double from_strain) {
    FrameIterator it{&r, from_strain, {}};
    return ++it;
  }
  static FrameIterator end() { return {}; }
  const Frame& operator*() const { return *current; }
  FrameIterator& operator++() {
    current = run->next_frame(from);
    if (!current) run = nullptr;
    return *this;
  }
  bool operator==(const FrameIterator& o) const { return run == o.run; }
};

void bind_run(py::module_& m) {
  py::class_<Run>(m, "Run", R"(A run opened once: an archive (*.h5) or a stream, ours or imported
(gs-analyze import). parameters is its /parameters as text; observables() its samples as
arrays (a stream is read through for them, leaving no frame to read); frames(from_strain)
iterates its frames in order; frame(k) reads any frame of an archive.)")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("source", &Run::source)
      .def_property_readonly("parameters", [](const Run& r) { return py::dict(py::cast(r.parameters())); })
      .def_property_readonly("inertial_number", &Run::inertial_number)
      .def_property_readonly("cohesion_number", &Run::cohesion_number)
      .def_property_readonly("shear_rate", &Run::shear_rate, "gamma-dot in reduced units (NaN when not given)")
      .def_property_readonly("tangential_force_absent", &Run::tangential_force_absent)
      .def_property_readonly("is_archive", &Run::is_archive)
      .def_property_readonly("frame_count", &Run::frame_count, "frames of an archive (0 for a stream)")
      .def_property_readonly("problem", &Run::problem, "empty, or what ended the run early")
      .def("number", py::overload_cast<std::string_view>(&Run::number, py::const_), py::arg("key"),
           "a numeric parameter by its key (NaN when absent or not a number)")
      .def("frame", &Run::frame, py::arg("index"))
      .def("observables", [](Run& r) { return observables_dict(r.all_observables()); },
           "every observable sample: arrays step, time, strain, stress (n, 4: xx, xy, yx, yy), pressure, "
           "solid_fraction, height, coordination, kinetic_energy")
      .def(
          "frames",
          [](Run& r, double from_strain) {
            return py::make_iterator<py::return_value_policy::copy>(FrameIterator::begin(r, from_strain), FrameIterator::end());
          },
          py::arg("from_strain") = -INFINITY, py::keep_alive<0, 1>(), "the frames at from_strain or later, in order");
}

}  // namespace

void bind_data(py::module_& m) {
  bind_box(m);
  bind_frame(m);
  bind_run(m);
}

}  // namespace gs::python
