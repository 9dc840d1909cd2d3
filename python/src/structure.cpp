// dodeca.structure: the space-frame analysis (api::structure, as `dodeca structure`).

#include "common.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/api/structure.hpp"
#include "dodeca/structure/stiffness.hpp"

namespace dodeca::python {

using Structure = Result<api::StructureReport>;

namespace {

/// 3 x k field as a k x 3 array (one row per joint), or None when the load case has none.
py::object rows_of(const MatrixX& field) {
  if (field.size() == 0) return py::none();
  return py::cast(MatrixX(field.transpose()));
}

const structure::Frame& frame_of(const Structure& r) { return r.report.analysis->frame(); }

}  // namespace

void expose_structure(py::module_& m) {
  py::class_<Structure> cls(m, "Structure", doc::structure);
  json_attribute(cls, "sigma1", {"sigma1"}, doc::indicators__StructureResult__sigma1);
  json_attribute(cls, "sigma2", {"sigma2"}, doc::indicators__StructureResult__sigma2);
  json_attribute(cls, "sigma1_rel_quadrotor", {"sigma1_rel_quadrotor"},
                 "σ1 / σ1 of the quadrotor with the same module parameters (None when relative=False).");
  json_attribute(cls, "sigma2_rel_quadrotor", {"sigma2_rel_quadrotor"},
                 "σ2 / σ2 of the quadrotor with the same module parameters (None when relative=False).");
  json_attribute(cls, "companions", {"companions"}, doc::indicators__StructureResult__forces_to_rotations);
  json_attribute(cls, "forces_to_rotations", {"companions", "forces_to_rotations"}, "rad/N (see companions).");
  json_attribute(cls, "moments_to_translations", {"companions", "moments_to_translations"}, "m/(N m) (see companions).");
  json_attribute(cls, "moments_to_rotations", {"companions", "moments_to_rotations"}, "rad/(N m) (see companions).");
  json_attribute(cls, "worst_member", {"worst_member"},
                 "The member of σ2: {index, module, joints, axial_load_per_unit_force}.");
  json_attribute(cls, "sigma2_method", {"sigma2_method"}, doc::indicators__StructureResult__sigma2_method);
  json_attribute(cls, "sigma2_certified", {"sigma2_certified"}, doc::indicators__StructureResult__sigma2_certified);
  json_attribute(cls, "section", {"section"}, "The tube section: {area_m2, moment_m4, torsion_m4, youngs_modulus_pa, "
                                              "shear_modulus_pa}.");
  json_attribute(cls, "load_case", {"load_case"}, "The load case's summary as `dodeca structure --json` has it.");
  json_attribute(cls, "modal", {"modal"}, "{frequencies_hz, hover_rotor_hz, total_mass_kg} when modal=True, else None.");
  cls.def_property_readonly(
         "joints",
         [](const Structure& r) {
           const structure::Frame& f = frame_of(r);
           Eigen::MatrixX3d out(f.num_joints(), 3);
           for (int j = 0; j < f.num_joints(); ++j) out.row(j) = structure::joint_m(f, j).transpose();
           return out;
         },
         "Joint positions of the frame (n_joints x 3, metres, body frame).")
      .def_property_readonly(
          "members",
          [](const Structure& r) {
            const structure::Frame& f = frame_of(r);
            Eigen::Matrix<int, Eigen::Dynamic, 2> out(f.num_members(), 2);
            for (int i = 0; i < f.num_members(); ++i)
              out.row(i) << f.members[static_cast<std::size_t>(i)][0], f.members[static_cast<std::size_t>(i)][1];
            return out;
          },
          "Members as joint index pairs (n_members x 2, int).")
      .def_property_readonly(
          "member_module",
          [](const Structure& r) {
            const auto& mm = frame_of(r).member_module;
            return Eigen::VectorXi(Eigen::Map<const Eigen::VectorXi>(mm.data(), static_cast<Eigen::Index>(mm.size())));
          },
          "Module of each member (n_members, int).")
      .def_property_readonly(
          "displacement", [](const Structure& r) { return rows_of(r.report.load_case.fields.displacement); },
          "Joint translations of the load case (n_joints x 3, m).")
      .def_property_readonly(
          "rotation", [](const Structure& r) { return rows_of(r.report.load_case.fields.rotation); },
          "Joint rotations of the load case (n_joints x 3, rad), None for the physical load cases.")
      .def_property_readonly(
          "force", [](const Structure& r) { return rows_of(r.report.load_case.fields.force); },
          "Applied joint forces of the load case (n_joints x 3, N).")
      .def_property_readonly(
          "axial_load", [](const Structure& r) { return r.report.load_case.fields.axial_load; },
          "Member axial loads of the load case (n_members, N, tension positive).");
  json_dict(cls, doc::structure__to_json);
  cls.def("__repr__", [](const Structure& r) {
    return "<dodeca.Structure '" + r.report.name + "': sigma1 " + api::plain(r.report.result.sigma1) + " m/N>";
  });

  m.def(
      "structure",
      [](const Configuration& c, const std::string& load_case, const std::string& backend, bool balanced_only,
         bool relative, bool modal, std::optional<std::string> render, std::optional<std::string> vtu,
         std::optional<std::string> frame3dd) {
        api::StructureRequest q;
        q.load_case = load_case;
        q.backend = backend;
        q.balanced_only = balanced_only;
        q.relative = relative;
        q.modal = modal;
        api::StructureReport r = [&] {
          py::gil_scoped_release release;
          api::StructureReport out = api::structure(c, q);
          api::write_structure_files(out, render.value_or(""), vtu.value_or(""), frame3dd.value_or(""));
          return out;
        }();
        nlohmann::json j = api::to_json(r);
        return Structure{std::move(r), std::move(j)};
      },
      py::arg("cfg"), py::kw_only(), py::arg("load_case") = "worst", py::arg("backend") = "cholmod",
      py::arg("balanced_only") = false, py::arg("relative") = true, py::arg("modal") = false,
      py::arg("render") = py::none(), py::arg("vtu") = py::none(), py::arg("frame3dd") = py::none(),
      paragraphs({"The space-frame analysis of `cfg`, as `dodeca structure`.", doc::structure,
                  parameters({{"load_case", doc::structure__StructureRequest__load_case},
                              {"backend", doc::structure__StructureRequest__backend},
                              {"balanced_only", doc::structure__StructureRequest__balanced_only},
                              {"relative", doc::structure__StructureRequest__relative},
                              {"modal", doc::structure__StructureRequest__modal},
                              {"render, vtu, frame3dd", doc::structure__write_structure_files}}),
                  doc::structure__structure})
          .c_str());
}

}  // namespace dodeca::python
