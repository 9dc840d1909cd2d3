// The Python module `dodeca` (its compiled part `dodeca._dodeca`): one expose_* function per
// capability, each in its own file, all over the library's entry points (dodeca/api/*.hpp).

#include "common.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_dodeca, m) {
  namespace dp = dodeca::python;
  m.doc() =
      "dodeca: design, analyse and fly modular multirotor vehicles built from dodecahedron-shaped rotor "
      "modules. A thin layer over the C++ library: the same entry points as the `dodeca` command line, "
      "so the same numbers and the same JSON keys.";
  // Classes and signatures are named after the public package (dodeca.Configuration, not
  // dodeca._dodeca.Configuration): pybind11 takes the module name from __name__ when it creates them.
  const py::object own_name = m.attr("__name__");
  m.attr("__name__") = "dodeca";
  m.attr("__version__") = DODECA_VERSION;
  dp::expose_errors(m);
  dp::expose_configuration(m);
  dp::expose_model(m);
  dp::expose_allocate(m);
  dp::expose_structure(m);
  dp::expose_optimize(m);
  dp::expose_simulate(m);
  dp::expose_export(m);
  m.attr("__name__") = own_name;
}
