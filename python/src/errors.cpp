// The Python exception classes: one per CLI exit code, each with that code as `exit_code`.
#include "holoplan_py.hpp"

#include <array>

namespace holoplan::python {
namespace {

// Owned for the life of the interpreter (module objects are never freed before it ends).
std::array<PyObject*, 6> g_classes{};

PyObject* new_class(py::module_& m, const char* name, const char* doc, PyObject* bases, int exit_code) {
  const std::string qualified = std::string("holoplan.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!cls) throw py::error_already_set();
  py::handle(cls).attr("exit_code") = exit_code;
  m.add_object(name, py::handle(cls));
  return cls;
}

}  // namespace

void register_errors(py::module_& m) {
  g_classes[1] = new_class(m, "Error",
                           "Any holoplan failure; `exit_code` is the CLI's exit code for it (1: internal error).",
                           PyExc_RuntimeError, 1);
  // Bad input is also a ValueError, so that code catching ValueError for bad arguments keeps working.
  const py::tuple bad_bases = py::make_tuple(py::handle(g_classes[1]), py::handle(PyExc_ValueError));
  g_classes[2] = new_class(m, "BadInputError",
                           "Bad arguments, or a bad, missing or unreadable file (the CLI's exit code 2).",
                           bad_bases.ptr(), 2);
  g_classes[3] = new_class(m, "NoPathError", "Planning found no path within its limits (exit code 3).", g_classes[1], 3);
  g_classes[4] = new_class(m, "TimingError", "No trajectory meets the vehicle's limits (exit code 4).", g_classes[1], 4);
  g_classes[5] = new_class(m, "ExecutionError",
                           "The run started and the vehicle did not complete it (exit code 5).", g_classes[1], 5);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Failure& f) {
      PyErr_SetString(g_classes[static_cast<int>(f.kind)], f.what());
    }
  });
}

}  // namespace holoplan::python
