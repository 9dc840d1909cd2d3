// The library's error vocabulary (dodeca/status.hpp) as Python exceptions, registered once:
// InputError -> dodeca.InputError (a ValueError), InfeasibleError -> dodeca.Infeasible,
// SolverError -> dodeca.SolverError with the solver's status; all derive from dodeca.Error.
// The message is the library's, i.e. what the CLI prints after "dodeca: error: " and the like.

#include "common.hpp"
#include "dodeca/status.hpp"

namespace dodeca::python {
namespace {

/// A new exception class `dodeca.<name>` with the given base classes.
py::object new_exception(py::module_& m, const char* name, py::handle bases, const char* doc) {
  const std::string qualified = std::string("dodeca.") + name;
  py::object cls = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr));
  if (!cls) throw py::error_already_set();
  m.add_object(name, cls);
  return cls;
}

}  // namespace

void expose_errors(py::module_& m) {
  // The classes live as long as the module, which holds a reference to each; the translator
  // below uses them through these statics.
  static PyObject* error = nullptr;
  static PyObject* input = nullptr;
  static PyObject* infeasible = nullptr;
  static PyObject* solver = nullptr;
  error = new_exception(m, "Error", PyExc_Exception, "Base class of the errors dodeca raises.").release().ptr();
  input = new_exception(m, "InputError", py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)),
                        doc::status__InputError)
              .release()
              .ptr();
  infeasible = new_exception(m, "Infeasible", py::make_tuple(py::handle(error)), doc::status__InfeasibleError)
                   .release()
                   .ptr();
  solver = new_exception(m, "SolverError", py::make_tuple(py::handle(error)),
                         paragraphs({doc::status__SolverError,
                                     "Attributes: status (\"limit\" or \"failure\"), solver_status (the solver's "
                                     "own word, or \"\")."})
                             .c_str())
               .release()
               .ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input, e.what());
    } catch (const InfeasibleError& e) {
      PyErr_SetString(infeasible, e.what());
    } catch (const SolverError& e) {
      py::object err = py::handle(solver)(e.what());
      err.attr("status") = to_string(e.status());
      err.attr("solver_status") = e.solver_status();
      PyErr_SetObject(solver, err.ptr());
    }
  });
}

}  // namespace dodeca::python
