// dodeca.allocate: control allocation (api::allocate, as `dodeca allocate`).

#include "common.hpp"
#include "dodeca/api/allocate.hpp"

namespace dodeca::python {

using Allocation = Result<api::AllocateReport>;

namespace {

/// Σ from a 6 x 6 array or 6 variances (api::sigma_from_list after flattening row-major).
Matrix6 sigma_of(const py::object& sigma) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(sigma);
  if (!a) throw InputError("--sigma: expected 6 variances (diagonal) or 36 entries (row-major 6x6) as numbers");
  return api::sigma_from_list(std::vector<double>(a.data(), a.data() + a.size()));
}

}  // namespace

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

  m.def(
      "allocate",
      [](const Configuration& c, const std::string& method, double s, std::optional<std::string> solver,
         std::optional<VectorX> hover_input, py::object sigma, int max_iterations, bool global_authority,
         double global_max_seconds, bool failures, std::optional<std::string> sweep_dir, int sweep_points) {
        api::AllocateRequest q;
        q.method = method;
        q.s = s;
        if (solver) q.solver = *solver;
        q.hover_input = std::move(hover_input);
        if (!sigma.is_none()) q.sigma = sigma_of(sigma);
        q.max_iterations = max_iterations;
        q.global_authority = global_authority;
        q.global_max_seconds = global_max_seconds;
        q.failures = failures;
        if (sweep_dir) q.sweep_dir = *sweep_dir;
        q.sweep_points = sweep_points;
        api::AllocateReport r = [&] {
          py::gil_scoped_release release;
          return api::allocate(c, q);
        }();
        nlohmann::json j = api::to_json(r);
        return Allocation{std::move(r), std::move(j)};
      },
      py::arg("cfg"), py::arg("method") = "sphere", py::arg("s") = 1.0, py::arg("solver") = py::none(),
      py::arg("hover_input") = py::none(), py::kw_only(), py::arg("sigma") = py::none(),
      py::arg("max_iterations") = 1000, py::arg("global_authority") = true,
      py::arg("global_max_seconds") = 0.0, py::arg("failures") = false,
      py::arg("sweep_dir") = py::none(), py::arg("sweep_points") = 41,
      paragraphs({"A proper control-allocation matrix of `cfg`, as `dodeca allocate`.", doc::allocate,
                  parameters({{"method", doc::allocate__AllocateRequest__method},
                              {"s", doc::allocate__AllocateRequest__s},
                              {"solver", std::string(doc::allocate__AllocateRequest__solver) + "; None: the CLI's default"},
                              {"hover_input", doc::allocate__AllocateRequest__hover_input},
                              {"sigma", std::string(doc::allocate__AllocateRequest__sigma) +
                                         "; a 6 x 6 array or 6 variances"},
                              {"max_iterations", doc::allocate__AllocateRequest__max_iterations},
                              {"global_authority", doc::allocate__AllocateRequest__global_authority},
                              {"global_max_seconds", doc::allocate__AllocateRequest__global_max_seconds},
                              {"failures", doc::allocate__AllocateRequest__failures},
                              {"sweep_dir", doc::allocate__AllocateRequest__sweep_dir},
                              {"sweep_points", doc::allocate__AllocateRequest__sweep_points}}),
                  doc::allocate__allocate})
          .c_str());
}

}  // namespace dodeca::python
