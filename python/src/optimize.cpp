// dodeca.optimize: configuration optimisation (api::optimize, as `dodeca optimize`), run with the
// GIL released; Ctrl-C (KeyboardInterrupt) or CancelToken.request() ends it with the best so far.

#include "common.hpp"
#include "dodeca/api/optimize.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/optimize/malloc_tuning.hpp"

namespace dodeca::python {

using Optimization = Result<api::OptimizeReport>;

namespace {

/// The CLI's --min-authority list from {axis: value} or ["AXIS=VALUE", ...].
std::vector<optimize::MinAuthority> min_authority_of(const py::object& spec) {
  std::vector<optimize::MinAuthority> out;
  if (spec.is_none()) return out;
  if (py::isinstance<py::dict>(spec)) {
    for (const auto& [axis, value] : py::reinterpret_borrow<py::dict>(spec))
      out.push_back(api::parse_min_authority(std::string(py::str(axis)) + "=" + std::string(py::str(value))));
  } else {
    for (const std::string& kv : spec.cast<std::vector<std::string>>()) out.push_back(api::parse_min_authority(kv));
  }
  return out;
}

struct OptimizeArgs {
  int modules, dof;
  std::string objective;
  std::optional<double> time_limit;
  std::optional<unsigned long long> seed;
  std::optional<int> threads;
  std::string method;
  py::object progress;
  std::optional<long long> iterations;
  std::optional<int> rounds;
  py::object min_authority;
  int layers;
  bool wake;
  std::string hover;
  double s;
  int graph_radius;
  std::optional<double> warm_start;
  double max_hover_deflection;
  std::optional<Configuration> start;
  py::object module;
  std::optional<CancelToken> cancel;
  std::optional<long long> node_limit, start_samples;
  std::optional<int> root_cut_passes;
};

api::OptimizeRequest request_of(const OptimizeArgs& a) {
  api::OptimizeRequest q;
  q.modules = a.modules;
  q.dof = a.dof;
  q.objective = a.objective;
  q.method = a.method;
  if (a.time_limit) q.time_limit = *a.time_limit;
  if (a.seed) q.seed = *a.seed;
  if (a.threads) q.threads = *a.threads;
  if (a.iterations) q.iterations = *a.iterations;
  q.rounds = api::rounds_or_default(a.rounds, a.iterations.has_value());
  q.min_authority = min_authority_of(a.min_authority);
  q.layers = a.layers;
  q.wake = a.wake;
  q.hover = a.hover;
  q.s = a.s;
  q.graph_radius = a.graph_radius;
  if (a.warm_start) q.warm_start = *a.warm_start;
  q.max_hover_deflection = a.max_hover_deflection;
  if (!a.module.is_none()) q.params = module_params_from_json(to_json(a.module, "module"), "module");
  if (a.start) {
    q.start = a.start->modules();
    q.params = a.start->params();
  }
  if (a.cancel) q.cancel = *a.cancel;
  if (a.node_limit) q.node_limit = *a.node_limit;
  if (a.start_samples) q.start_samples = *a.start_samples;
  if (a.root_cut_passes) q.root_cut_passes = *a.root_cut_passes;
  return q;
}

Optimization run(const OptimizeArgs& a) {
  const api::OptimizeRequest q = request_of(a);
  PythonProgress progress(a.progress, q.cancel);
  const optimize::ProgressCallback callback = [&progress](const optimize::Progress& p) {
    progress([&p] { return from_json(api::progress_json(p)); });
  };
  std::optional<py::error_already_set> interrupt;
  api::OptimizeReport r = run_interruptible(q.cancel, interrupt, [&] { return api::optimize(q, callback); });
  progress.rethrow();
  // Ctrl-C with nothing found yet: nothing to return, so the KeyboardInterrupt goes on.
  if (interrupt && r.best.empty()) throw std::move(*interrupt);
  nlohmann::json j = api::to_json(r);
  return Optimization{std::move(r), std::move(j)};
}

}  // namespace

void expose_optimize(py::module_& m) {
  m.def("tune_allocator_for_solvers", &optimize::tune_allocator_for_solvers,
        doc::malloc_tuning__tune_allocator_for_solvers);
  py::class_<CancelToken>(m, "CancelToken", doc::cancel)
      .def(py::init<>())
      .def("request", &CancelToken::request, doc::cancel__CancelToken__request)
      .def_property_readonly("requested", &CancelToken::requested, "True once request() was called.");

  py::class_<Optimization> cls(m, "Optimization", doc::optimize);
  cls.def_property_readonly(
      "configuration",
      [](const Optimization& r) { return r.report.config ? py::cast(*r.report.config) : py::object(py::none()); },
      "The best configuration found (None if interrupted before anything was found).");
  json_attribute(cls, "value", {"value"}, "The objective's value of the configuration (None if nothing was found).");
  json_attribute(cls, "status", {"status"}, doc::optimize__OptimizeReport__status);
  json_attribute(cls, "gap", {"gap"}, "Relative gap to the bound (None when no bound is known: the search).");
  json_attribute(cls, "bound", {"bound"}, "The proven bound of the MIP or of certify (None for the search).");
  json_attribute(cls, "recheck", {"recheck"},
                 paragraphs({"The independent re-check: {valid, dof, wake_violations, value, agrees, program_status}.",
                             doc::optimize__Recheck__agrees})
                     .c_str());
  json_attribute(cls, "seconds", {"seconds"}, "Wall-clock seconds of the run.");
  json_attribute(cls, "message", {"message"}, "What the run did or why it stopped.");
  json_dict(cls, doc::optimize__to_json);
  cls.def("__repr__", [](const Optimization& r) {
    return "<dodeca.Optimization " + r.report.request.objective + ": " + to_string(r.report.status) + ">";
  });

  m.def(
      "optimize",
      [](int modules, int dof, const std::string& objective, std::optional<double> time_limit,
         std::optional<unsigned long long> seed, std::optional<int> threads, const std::string& method,
         py::object progress, std::optional<long long> iterations, std::optional<int> rounds, py::object min_authority,
         int layers, bool wake, const std::string& hover, double s, int graph_radius, std::optional<double> warm_start,
         double max_hover_deflection, std::optional<Configuration> start, py::object module,
         std::optional<CancelToken> cancel, std::optional<long long> node_limit, std::optional<long long> start_samples,
         std::optional<int> root_cut_passes) {
        return run({modules, dof, objective, time_limit, seed, threads, method, std::move(progress), iterations, rounds,
                    std::move(min_authority), layers, wake, hover, s, graph_radius, warm_start, max_hover_deflection,
                    std::move(start), std::move(module), std::move(cancel), node_limit, start_samples,
                    root_cut_passes});
      },
      py::arg("modules"), py::arg("dof"), py::arg("objective") = "torque", py::arg("time_limit") = py::none(),
      py::arg("seed") = py::none(), py::arg("threads") = py::none(), py::arg("method") = "search",
      py::arg("progress") = py::none(), py::kw_only(), py::arg("iterations") = py::none(),
      py::arg("rounds") = py::none(), py::arg("min_authority") = py::none(), py::arg("layers") = 0, py::arg("wake") = true,
      py::arg("hover") = "min-norm", py::arg("s") = 1.0, py::arg("graph_radius") = 1,
      py::arg("warm_start") = py::none(), py::arg("max_hover_deflection") = 0.0, py::arg("start") = py::none(),
      py::arg("module") = py::none(), py::arg("cancel") = py::none(), py::arg("node_limit") = py::none(),
      py::arg("start_samples") = py::none(), py::arg("root_cut_passes") = py::none(),
      paragraphs(
          {"The best configuration of `modules` modules with `dof` DOF, as `dodeca optimize`.", doc::optimize,
           "Runs with the GIL released. Ctrl-C (KeyboardInterrupt) or cancel.request() stops it and returns the "
           "best so far with status \"interrupted\" (the KeyboardInterrupt is raised only when nothing was found "
           "yet). progress(dict) is called with the CLI's progress fields: " +
               std::string(doc::optimize__progress_json),
           parameters({{"objective", doc::optimize__OptimizeRequest__objective},
                       {"time_limit", std::string(doc::optimize__OptimizeRequest__time_limit) + "; None: 60"},
                       {"seed", "random seed of the search; None: 1"},
                       {"threads", "worker threads; None: 2"},
                       {"method", doc::optimize__OptimizeRequest__method},
                       {"iterations", std::string(doc::optimize__OptimizeRequest__iterations) + "; None: 200000"},
                       {"rounds", "search rounds (0: until time_limit); None: 0 (the anytime search) unless "
                                  "iterations is given, then 1 (a reproducible run), as the CLI's --rounds"},
                       {"min_authority", "lower bounds on the Moore-Penrose authority: {axis: value} or "
                                      "[\"AXIS=VALUE\", ...] (" +
                                          std::string(doc::optimize__parse_min_authority) + ")"},
                       {"layers", doc::optimize__OptimizeRequest__layers},
                       {"wake", doc::optimize__OptimizeRequest__wake},
                       {"hover", doc::optimize__OptimizeRequest__hover},
                       {"s", doc::optimize__OptimizeRequest__s},
                       {"graph_radius", doc::optimize__OptimizeRequest__graph_radius},
                       {"warm_start", doc::optimize__OptimizeRequest__warm_start},
                       {"max_hover_deflection", doc::optimize__OptimizeRequest__max_hover_deflection},
                       {"start", std::string(doc::optimize__OptimizeRequest__start) + " (its module parameters are used)"},
                       {"module", "module parameters of the candidates: a file's `module` object"},
                       {"cancel", doc::optimize__OptimizeRequest__cancel},
                       {"node_limit", std::string(doc::optimize__OptimizeRequest__node_limit) + "; None: 0"},
                       {"start_samples", std::string(doc::optimize__OptimizeRequest__start_samples) + "; None: 0"},
                       {"root_cut_passes", std::string(doc::optimize__OptimizeRequest__root_cut_passes) + "; None: 400"}}),
           doc::optimize__optimize})
          .c_str());
}

}  // namespace dodeca::python
