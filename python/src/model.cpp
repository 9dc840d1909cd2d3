// dodeca.model: the vehicle model of a configuration (api::info, as `dodeca info`).

#include "common.hpp"
#include "dodeca/api/info.hpp"

namespace dodeca::python {

using Model = Result<api::InfoReport>;

void expose_model(py::module_& m) {
  py::class_<Model> cls(m, "Model", paragraphs({doc::info, doc::vehicle_model__VehicleSummary}).c_str());
  cls.def_property_readonly(
         "configuration", [](const Model& r) { return r.report.config; }, "The configuration analysed.")
      .def_property_readonly(
          "mass", [](const Model& r) { return r.report.summary.mass_kg; }, "Vehicle mass m_κ (kg, eq. 3).")
      .def_property_readonly(
          "inertia", [](const Model& r) { return r.report.summary.inertia_kgm2; },
          "Inertia about the centre of mass, body axes (3 x 3, kg m^2, eq. 4).")
      .def_property_readonly(
          "center_of_mass", [](const Model& r) { return r.report.summary.center_of_mass; },
          doc::vehicle_model__VehicleSummary__center_of_mass)
      .def_property_readonly(
          "M_tt", [](const Model& r) { return r.report.summary.actuation_matrix; },
          paragraphs({"Actuation matrix M_tt (6 x n): column i is the thrust and torque of module i per unit "
                      "input, rows fx fy fz tx ty tz (N, N m).",
                      doc::vehicle_model__actuation_matrix})
              .c_str())
      .def_property_readonly(
          "dof", [](const Model& r) { return r.report.summary.dof; }, doc::vehicle_model__degrees_of_freedom)
      .def_property_readonly(
          "singular_values", [](const Model& r) { return r.report.summary.singular_values; },
          "Singular values of M_tt, largest first.")
      .def_property_readonly(
          "hover_feasible", [](const Model& r) { return r.report.summary.hover.feasible; },
          doc::vehicle_model__hover_feasibility)
      .def_property_readonly(
          "hover_input",
          [](const Model& r) {
            const auto& h = r.report.summary.hover;
            return h.feasible ? py::cast(h.u) : py::object(py::none());
          },
          paragraphs({doc::vehicle_model__HoverFeasibility__u, "None when hover is not feasible."}).c_str())
      .def_property_readonly(
          "hover_input_pinv", [](const Model& r) { return r.report.summary.hover_input_pinv; },
          doc::vehicle_model__VehicleSummary__hover_input_pinv)
      .def_property_readonly(
          "thrust_to_weight", [](const Model& r) { return r.report.summary.hover.thrust_to_weight; },
          doc::vehicle_model__HoverFeasibility__thrust_to_weight)
      .def_property_readonly(
          "layers", [](const Model& r) { return r.report.summary.layers; }, "Number of layers of the configuration.")
      .def_property_readonly(
          "rotor_tilts_deg", [](const Model& r) { return r.report.summary.rotor_tilts_deg; },
          "Tilt of each rotor from +z (degrees).");
  json_attribute(cls, "hover", {"hover"}, "The hover check as `dodeca info --json` has it: {status, message, "
                                          "thrust_to_weight, input}.");
  json_attribute(cls, "module_list", {"module_list"}, doc::info__module_json);
  json_dict(cls, doc::info__to_json);
  cls.def("__repr__", [](const Model& r) {
    const auto& s = r.report.summary;
    return "<dodeca.Model '" + s.name + "': " + std::to_string(s.dof) + "DOF, hover " +
           (s.hover.feasible ? "feasible" : "not feasible") + ">";
  });

  m.def(
      "model",
      [](const Configuration& c) {
        api::InfoReport r = [&] {
          py::gil_scoped_release release;
          return api::info(c);
        }();
        nlohmann::json j = api::to_json(r);
        return Model{std::move(r), std::move(j)};
      },
      py::arg("cfg"), paragraphs({"The vehicle model of `cfg`, as `dodeca info`.", doc::info__info}).c_str());
}

}  // namespace dodeca::python
