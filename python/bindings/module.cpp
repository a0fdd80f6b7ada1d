// granshear._core: the analyses of analyze/analyses and the runs of lib/ for Python
// (docs/python.md). The package granshear (python/granshear) imports it; errors reach Python as
// granshear.InputError (bad data or a failed read) and ValueError (a bad argument).
#include "convert.hpp"
#include "error.hpp"
#include "version.hpp"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "granshear's runs and analyses on numpy arrays (docs/python.md)";
  m.attr("__version__") = gs::granshear_version;
  static py::exception<gs::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const gs::InputError& e) {
      input_error(e.what());
    } catch (const gs::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  gs::python::bind_data(m);
  gs::python::bind_analyses(m);
  gs::python::bind_structure(m);
}
