// dodeca.structure: the space-frame analysis (api::structure, as `dodeca structure`).

#include "common.hpp"
#include "schema_arguments.hpp"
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

  // Every computation option from api::structure_schema(); the files to write are this function's own.
  static const std::vector<OwnArgument> kOwn{{"render", "draw the deformed frame of the load case (.png or .svg)"},
                                             {"vtu", "write the frame with displacements and axial loads as VTK .vtu"},
                                             {"frame3dd", "write a Frame3DD .3dd input file with the load case"}};
  py::options options;
  options.disable_function_signatures();  // the docstring's first line is the schema's signature
  m.def(
      "structure",
      [](const Configuration& c, const py::args& args, const py::kwargs& kwargs) {
        api::StructureRequest q;
        std::map<std::string, py::object> own;
        read_arguments(q, api::structure_schema(), "structure", {}, args, kwargs, kOwn, own);
        auto text = [&own](const char* name) -> std::string {
          const auto it = own.find(name);
          return it == own.end() || it->second.is_none() ? std::string() : py::str(it->second).cast<std::string>();
        };
        const std::string render = text("render"), vtu = text("vtu"), frame3dd = text("frame3dd");
        api::StructureReport r = [&] {
          py::gil_scoped_release release;
          try {
            api::StructureReport out = api::structure(c, q);
            api::write_structure_files(out, render, vtu, frame3dd);
            return out;
          } catch (const InputError& e) {
            throw InputError(api::respelled(e.what(), api::FrontEnd::kPython));  // name the keyword
          }
        }();
        nlohmann::json j = api::to_json(r);
        return Structure{std::move(r), std::move(j)};
      },
      py::arg("cfg"),
      paragraphs({schema_docstring(api::structure_schema(), "structure", {}, kOwn),
                  "The space-frame analysis of `cfg`, as `dodeca structure`.", doc::structure,
                  doc::structure__write_structure_files, doc::structure__structure})
          .c_str());
}

}  // namespace dodeca::python
