// Arrays between numpy and granshear's types, for the Python module (python/bindings): every
// array is copied, checked for its shape, and named in the error a wrong one raises.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "frame.hpp"
#include "statistics.hpp"

namespace gs::python {

namespace py = pybind11;
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <class T>
py::array_t<T> to_numpy(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(T));
  return a;
}

inline py::array_t<double> to_numpy(const std::vector<Vec2>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t(2)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < v.size(); ++k) {
    m(k, 0) = v[k].x;
    m(k, 1) = v[k].y;
  }
  return a;
}

/// An (n, 2) array as points; ValueError naming `what` otherwise.
inline std::vector<Vec2> to_points(const Doubles& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw py::value_error(std::string(what) + " must be an array of shape (n, 2)");
  auto r = a.unchecked<2>();
  std::vector<Vec2> out(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = {r(k, 0), r(k, 1)};
  return out;
}

/// A 1D array of n values (n = -1: any length); ValueError naming `what` otherwise.
template <class T>
std::vector<T> to_vector(const py::array_t<T, py::array::c_style | py::array::forcecast>& a, const char* what,
                         py::ssize_t n = -1) {
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw py::value_error(std::string(what) + " must be a 1D array" +
                          (n >= 0 ? " of " + std::to_string(n) + " values" : std::string()));
  return std::vector<T>(a.data(), a.data() + a.shape(0));
}

inline py::dict estimate(const analyze::Estimate& e) {
  py::dict d;
  d["mean"] = e.mean;
  d["error"] = e.error;
  d["plateau"] = e.plateau;  // the blocking reached its plateau (docs/structure.md, "Error bars")
  return d;
}

inline py::dict fit(const analyze::ExponentialFit& f) {
  py::dict d;
  d["scale"] = f.holds ? f.scale : NAN;
  d["scale_error"] = f.holds ? f.scale_error : NAN;
  d["amplitude"] = f.amplitude;
  d["range_min"] = f.x_min;
  d["range_max"] = f.x_max;
  d["points"] = f.points;
  d["residual"] = f.residual;
  d["holds"] = f.holds;
  d["verdict"] = f.verdict;
  return d;
}

void bind_data(py::module_& m);
void bind_analyses(py::module_& m);
void bind_structure(py::module_& m);

}  // namespace gs::python
