// dodeca.optimize: configuration optimisation (api::optimize, as `dodeca optimize`), run with the
// GIL released; Ctrl-C (KeyboardInterrupt) or CancelToken.request() ends it with the best so far.

#include "common.hpp"
#include "schema_arguments.hpp"
#include "dodeca/api/optimize.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/optimize/malloc_tuning.hpp"

namespace dodeca::python {

using Optimization = Result<api::OptimizeReport>;

namespace {

/// The options that are not the schema's: what to call back, where to start, what to cancel with.
struct OwnValues {
  py::object progress;
  std::optional<Configuration> start;
  py::object module;
  std::optional<CancelToken> cancel;
};

OwnValues own_values(std::map<std::string, py::object>& own) {
  OwnValues v;
  auto get = [&own](const char* name) {
    const auto it = own.find(name);
    return it == own.end() ? py::object(py::none()) : it->second;
  };
  v.progress = get("progress");
  v.module = get("module");
  if (!get("start").is_none()) v.start = get("start").cast<Configuration>();
  if (!get("cancel").is_none()) v.cancel = get("cancel").cast<CancelToken>();
  return v;
}

Optimization run(api::OptimizeRequest& q, const OwnValues& a) {
  if (!a.module.is_none()) q.params = module_params_from_json(to_json(a.module, "module"), "module");
  if (a.start) {
    q.start = a.start->modules();
    q.params = a.start->params();
  }
  if (a.cancel) q.cancel = *a.cancel;
  PythonProgress progress(a.progress, q.cancel);
  const optimize::ProgressCallback callback = [&progress](const optimize::Progress& p) {
    progress([&p] { return from_json(api::progress_json(p)); });
  };
  std::optional<py::error_already_set> interrupt;
  api::OptimizeReport r = run_interruptible(q.cancel, interrupt, [&] {
    try {
      return api::optimize(q, callback);
    } catch (const InputError& e) {
      throw InputError(api::respelled(e.what(), api::FrontEnd::kPython));  // name the keyword
    }
  });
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

  // Every computation option from api::optimize_schema(); the call-backs and the start are this function's own.
  static const std::vector<std::string> kPositional{"modules", "dof", "objective", "time_limit", "seed",
                                                    "threads", "method", "progress"};
  static const std::vector<OwnArgument> kOwn{
      {"progress", "progress(dict) is called with the CLI's progress fields: " + std::string(doc::optimize__progress_json)},
      {"start", std::string(doc::optimize__OptimizeRequest__start) + " (its module parameters are used)"},
      {"module", "module parameters of the candidates: a file's `module` object"},
      {"cancel", doc::optimize__OptimizeRequest__cancel}};
  py::options options;
  options.disable_function_signatures();  // the docstring's first line is the schema's signature
  m.def(
      "optimize",
      [](const py::args& args, const py::kwargs& kwargs) {
        api::OptimizeRequest q;
        std::map<std::string, py::object> own;
        read_arguments(q, api::optimize_schema(), "optimize", kPositional, args, kwargs, kOwn, own);
        return run(q, own_values(own));
      },
      paragraphs({schema_docstring(api::optimize_schema(), "optimize", kPositional, kOwn, ""),
                  "The best configuration of `modules` modules with `dof` DOF, as `dodeca optimize`.", doc::optimize,
                  "Runs with the GIL released. Ctrl-C (KeyboardInterrupt) or cancel.request() stops it and returns the "
                  "best so far with status \"interrupted\" (the KeyboardInterrupt is raised only when nothing was "
                  "found yet).",
                  doc::optimize__optimize})
          .c_str());
}

}  // namespace dodeca::python
