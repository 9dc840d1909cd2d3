// dodeca.Configuration and the built-ins: everything goes through the configuration file's own
// reader and writer (dodeca/config/config_io.hpp), so Python accepts exactly what a file accepts
// and reports the same errors.

#include "common.hpp"
#include "dodeca/api/config_source.hpp"
#include "dodeca/api/info.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::python {
namespace {

/// `modules` (and `module`, `name`) as a configuration object of the file format.
Configuration from_keywords(py::handle modules, py::handle module, py::handle name) {
  nlohmann::json j = {{"format", kConfigFormat}, {"version", kConfigVersion}, {"modules", to_json(modules, "modules")}};
  if (!module.is_none()) j["module"] = to_json(module, "module");
  if (!name.is_none()) j["name"] = to_json(name, "name");
  return config_from_json(j);
}

py::tuple lattice_tuple(const LatticePoint& p) { return py::make_tuple(p[0], p[1], p[2]); }

/// The catalogue: the built-ins and the rotor directions H.
void expose_catalogue(py::module_& m) {
  m.def(
      "builtins",
      [] {
        std::vector<std::string> names;
        for (const auto& b : builtin_list()) names.push_back(b.name);
        return names;
      },
      paragraphs({"Names of the built-in configurations (usable with Configuration.builtin).",
                  doc::builtins__builtin_list})
          .c_str());
  m.def(
      "builtins_info", [] { return from_json(api::builtins_json()["configurations"]); },
      paragraphs({"The built-ins as `dodeca list --json` lists them: a list of dicts {name, description, "
                  "modules, layers, dof}."})
          .c_str());
  m.def(
      "rotor_directions",
      [] {
        const auto& H = geometry::rotor_directions();
        Eigen::MatrixX3d out(static_cast<Eigen::Index>(H.size()), 3);
        for (const auto& d : H) out.row(d.index) = d.eta.transpose();
        return out;
      },
      paragraphs({"The 20 feasible rotor directions H as a (20, 3) array; row k is direction k (unit "
                  "vector, body frame). Any row is a valid `rotor` of a module.",
                  doc::rotor_directions__rotor_directions})
          .c_str());
}

}  // namespace

void expose_configuration(py::module_& m) {
  expose_catalogue(m);
  py::class_<Configuration> cls(m, "Configuration",
                                paragraphs({doc::configuration__Configuration, doc::configuration,
                                            "Construct it from the keys of the configuration file: "
                                            "Configuration(modules=[{\"lattice\": (i, j, k), \"rotor\": \"up\", "
                                            "\"spin\": \"cw\"}, ...], module={...}, name=...), or with "
                                            "Configuration.builtin / from_json / load."})
                                    .c_str());
  cls.def(py::init([](py::object modules, py::object module, py::object name) {
            return from_keywords(modules, module, name);
          }),
          py::arg("modules"), py::arg("module") = py::none(), py::arg("name") = py::none(),
          paragraphs({"A configuration from the keys of the file format (docs/configuration.md), read by the "
                      "file's own parser.",
                      parameters({{"modules", "list of {\"lattice\": (i, j, k), \"rotor\": ..., \"spin\": \"cw\" | "
                                               "\"ccw\"}; rotor \"up\", \"down\", [x, y, z] or {\"tilt_deg\", "
                                               "\"azimuth_deg\"}"},
                                  {"module", "the file's `module` object: a preset and/or overrides (default "
                                             "preset prototype)"},
                                  {"name", "the configuration's name (default \"unnamed\")"}}),
                      doc::config_io__config_from_json})
              .c_str())
      .def_static(
          "builtin", [](const std::string& name) { return builtin(name); }, py::arg("name"), doc::builtins__builtin)
      .def_static(
          "from_json", [](const std::string& text) { return config_from_text(text); }, py::arg("text"),
          doc::config_io__config_from_text)
      .def_static(
          "load", [](const std::string& path) { return load_config_file(path); }, py::arg("path"),
          doc::config_io__load_config_file)
      .def(
          "to_json", [](const Configuration& c, int indent) { return config_to_json(c).dump(indent); },
          py::arg("indent") = 2, paragraphs({"The configuration as JSON text of the file format.",
                                             doc::config_io__config_to_json})
                                     .c_str())
      .def("save", [](const Configuration& c, const std::string& path) { save_config_file(c, path); },
           py::arg("path"), doc::config_io__save_config_file)
      .def_property_readonly("name", &Configuration::name, "The configuration's name.")
      .def_property_readonly(
          "modules", [](const Configuration& c) { return from_json(config_to_json(c)["modules"]); },
          "The modules as in the file: a list of dicts {lattice, rotor, spin}.")
      .def_property_readonly(
          "module", [](const Configuration& c) { return from_json(module_params_to_json(c.params())); },
          "The module parameters as the file's `module` object (every key written).")
      .def_property_readonly("layers", &Configuration::num_layers, doc::configuration__Configuration__num_layers)
      .def("__len__", &Configuration::size)
      .def("__repr__",
           [](const Configuration& c) {
             return "<dodeca.Configuration '" + c.name() + "': " + std::to_string(c.size()) + " modules, " +
                    std::to_string(c.num_layers()) + " layer(s)>";
           })
      .def(
          "free_sites",
          [](const Configuration& c) {
            py::list out;
            for (const LatticePoint& p : free_sites(c)) out.append(lattice_tuple(p));
            return out;
          },
          paragraphs({"Lattice points (i, j, k) as tuples where one more module keeps the configuration valid.",
                      doc::configuration__free_sites})
              .c_str())
      .def(
          "with_module",
          [](const Configuration& c, py::object lattice, py::object rotor, py::object spin) {
            const std::string path = "modules[" + std::to_string(c.size()) + "]";
            const nlohmann::json entry = {{"lattice", to_json(lattice, path + ".lattice")},
                                          {"rotor", to_json(rotor, path + ".rotor")},
                                          {"spin", to_json(spin, path + ".spin")}};
            return c.with_module(module_spec_from_json(entry, path));
          },
          py::arg("lattice"), py::arg("rotor"), py::arg("spin"),
          paragraphs({doc::configuration__Configuration__with_module,
                      "The rotor in any form of the file: \"up\", \"down\", [x, y, z] or "
                      "{\"tilt_deg\", \"azimuth_deg\"}; spin \"cw\" or \"ccw\".",
                      doc::config_io__module_spec_from_json})
              .c_str())
      .def("without_module", &Configuration::without_module, py::arg("index"),
           doc::configuration__Configuration__without_module)
      .def(
          "with_module_params",
          [](const Configuration& c, py::object module) {
            return c.with_params(module_params_from_json(to_json(module, "module"), "module"));
          },
          py::arg("module"),
          paragraphs({"A copy with the module parameters of a file's `module` object (a preset, default "
                      "prototype, and overrides).",
                      doc::config_io__module_params_from_json})
              .c_str())
      .def(
          "with_overrides",
          [](const Configuration& c, const std::vector<std::string>& overrides) {
            return api::apply_overrides(c, overrides);
          },
          py::arg("overrides"),
          paragraphs({"A copy with the CLI's `--set` overrides applied to its current module parameters, e.g. "
                      "[\"tube.wall_m=0.0015\"].",
                      doc::config_source__apply_overrides})
              .c_str());
}

}  // namespace dodeca::python
