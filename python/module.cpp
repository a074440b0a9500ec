// The harmex Python module (harmex._harmex, re-exported by the harmex package): the
// exceptions, then each part of the library (bindings.hpp).
#include <Python.h>

#include "bindings.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/config.hpp"

namespace harmex::python {

namespace {

/// A new exception class harmex.<name> with the given bases, added to the module. The
/// classes live as long as the interpreter (the module holds them), so raw pointers do.
PyObject* add_exception(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string qualified = std::string("harmex.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (cls == nullptr) throw py::error_already_set();
  m.add_object(name, py::reinterpret_borrow<py::object>(cls));
  return cls;
}

}  // namespace

}  // namespace harmex::python

PYBIND11_MODULE(_harmex, m) {
  namespace py = pybind11;
  using namespace harmex::python;
  m.doc() =
      "harmex: autonomous 3D exploration with harmonic functions (Shade & Newman, ICRA 2011). "
      "Occupancy maps, dense grids and frontiers, the harmonic field and its streamline, "
      "simulated worlds and the exploration loop, with planners in C++ or Python.";

  // harmex::Error and its subclasses, with the library's one-line messages. A bad argument
  // or file content is also a ValueError, a file that cannot be read an OSError.
  static PyObject* error =
      add_exception(m, "Error", "Base of every error harmex raises (harmex::Error).",
                    py::make_tuple(py::handle(PyExc_Exception)));
  static PyObject* invalid_argument =
      add_exception(m, "InvalidArgument", "A parameter or argument outside its valid range.",
                    py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)));
  static PyObject* io_error =
      add_exception(m, "IoError", "A file that cannot be opened, read or written.",
                    py::make_tuple(py::handle(error), py::handle(PyExc_OSError)));
  static PyObject* parse_error =
      add_exception(m, "ParseError", "A file or setting whose content is malformed.",
                    py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const harmex::ParseError& e) {
      PyErr_SetString(parse_error, e.what());
    } catch (const harmex::InvalidArgument& e) {
      PyErr_SetString(invalid_argument, e.what());
    } catch (const harmex::IoError& e) {
      PyErr_SetString(io_error, e.what());
    } catch (const harmex::Error& e) {
      PyErr_SetString(error, e.what());
    }
  });

  init_map(m);
  init_field(m);
  init_sim(m);
  init_explore(m);
}
