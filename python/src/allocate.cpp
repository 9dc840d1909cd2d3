// dodeca.allocate: control allocation (api::allocate, as `dodeca allocate`).

#include "common.hpp"
#include "schema_arguments.hpp"
#include "dodeca/api/allocate.hpp"

namespace dodeca::python {

using Allocation = Result<api::AllocateReport>;

void expose_allocate(py::module_& m) {
  py::class_<Allocation> cls(m, "Allocation", doc::allocate);
  cls.def_property_readonly(
         "C", [](const Allocation& r) { return r.report.summary.result.C; },
         "The allocation matrix C (n x 6): u = u^h + C (t - t^h).")
      .def_property_readonly(
          "projector", [](const Allocation& r) { return r.report.problem.H; }, "The projector H (6 x 6).")
      .def_property_readonly(
          "hover_input", [](const Allocation& r) { return r.report.problem.u_h; }, "The hover input u^h (n).")
      .def_property_readonly(
          "sigma", [](const Allocation& r) { return r.report.summary.sigma; },
          "The command covariance Σ used (6 x 6, eq. 12).")
      .def_property_readonly(
          "dof", [](const Allocation& r) { return r.report.problem.rank; }, "DOF: rank of M_tt.");
  json_attribute(cls, "method", {"method"}, doc::allocate__AllocateRequest__method);
  json_attribute(cls, "radius", {"radius"}, "Radius of the largest ball (or ellipse) the allocation leaves.");
  json_attribute(cls, "authority", {"authority"},
                 "Authority of C: the largest feasible ball of each subspace, a dict keyed thrust_3d, torque_3d, fx, "
                 "fy, fz, tx, ty, tz (N, N m; None where not finite).");
  json_attribute(cls, "max_avg_power", {"max_avg_power"},
                 "Maximum average module power E|u|^1.5 (units of the power at u = 1).");
  json_attribute(cls, "status", {"solver", "status"}, "optimal | feasible (the library's status of the program).");
  json_attribute(cls, "solver", {"solver"}, "The solver's report: {name, status, solver_status, seconds, iterations, gap}.");
  json_attribute(cls, "global_authority", {"global_authority"},
                 "Exact authority of the reachable set T (dict as `authority`, plus sphere), or None.");
  json_attribute(cls, "authority_ratio", {"authority_ratio"}, "authority / global_authority per key, or None.");
  json_attribute(cls, "failures", {"failures"}, doc::allocate__AllocateRequest__failures);
  json_dict(cls, doc::allocate__to_json);
  cls.def("__repr__", [](const Allocation& r) {
    return "<dodeca.Allocation '" + r.report.name + "' " + r.report.request.method + ">";
  });

  // Every computation option from api::allocate_schema(); the sweep's folder is this function's own.
  static const std::vector<std::string> kPositional{"method", "s", "solver", "hover_input"};
  static const std::vector<OwnArgument> kOwn{
      {"sweep_dir", "write the data and pictures of Figs. 8-10 into this folder"}};
  py::options options;
  options.disable_function_signatures();  // the docstring's first line is the schema's signature
  m.def(
      "allocate",
      [](const Configuration& c, const py::args& args, const py::kwargs& kwargs) {
        api::AllocateRequest q;
        std::map<std::string, py::object> own;
        read_arguments(q, api::allocate_schema(), "allocate", kPositional, args, kwargs, kOwn, own);
        if (const auto it = own.find("sweep_dir"); it != own.end() && !it->second.is_none())
          q.sweep_dir = py::str(it->second).cast<std::string>();
        api::AllocateReport r = [&] {
          py::gil_scoped_release release;
          try {
            return api::allocate(c, q);
          } catch (const InputError& e) {
            throw InputError(api::respelled(e.what(), api::FrontEnd::kPython));  // name the keyword
          }
        }();
        nlohmann::json j = api::to_json(r);
        return Allocation{std::move(r), std::move(j)};
      },
      py::arg("cfg"),
      paragraphs({schema_docstring(api::allocate_schema(), "allocate", kPositional, kOwn),
                  "A proper control-allocation matrix of `cfg`, as `dodeca allocate`.", doc::allocate,
                  doc::allocate__allocate})
          .c_str());
}

}  // namespace dodeca::python
