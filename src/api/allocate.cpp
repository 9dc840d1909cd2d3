#include "dodeca/api/allocate.hpp"

#include "dodeca/allocation/sweep.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/api/limits.hpp"
#include "dodeca/render/sweep_plots.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {

nlohmann::json authority_json(const allocation::Authority& a) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < allocation::kNumSubspaces; ++k)
    j[allocation::subspace_names()[static_cast<std::size_t>(k)]] = num(a.radius[static_cast<std::size_t>(k)]);
  return j;
}

Matrix6 sigma_from_list(const std::vector<double>& v) {
  // The schema's reader of the field: the same sizes, range and messages as every front end's.
  std::optional<Matrix6> sigma;
  const Field<AllocateRequest>* f = allocate_schema().find("sigma");
  set_from_json(&sigma, f->info, nlohmann::json(v), "--sigma");
  return *sigma;
}

namespace {

/// Every numeric option in its range (limits.hpp).
void check_request(const AllocateRequest& q) {
  check(limits::kEllipseS, q.s);
  check(limits::kMaxIter, q.max_iterations);
  check(limits::kLawsonMaxIter, q.lawson_max_iterations);
  check(limits::kGlobalSeconds, q.global_max_seconds);
  check(limits::kSweepPoints, q.sweep_points);
  if (q.hover_input)
    for (Eigen::Index i = 0; i < q.hover_input->size(); ++i) check(limits::kHoverInput, (*q.hover_input)(i));
  if (q.sigma)
    for (Eigen::Index i = 0; i < q.sigma->size(); ++i) check(limits::kSigma, (*q.sigma)(i));
}

}  // namespace

const Schema<AllocateRequest>& allocate_schema() {
  using R = AllocateRequest;
  static const Schema<R> kSchema{
      "allocate",
      {
          {{"method", "", "pinv (Fact III.2), sphere (Program III.2), ellipse (Program III.3 with Q_s), power (Program III.4)",
            {}, {"pinv", "sphere", "ellipse", "power"}, {}, ""},
           &R::method},
          {{"s", "", "ellipse parameter s of Q_s = diag(I/s, s I): thrust N against torque N m", limits::kEllipseS, {}, {}, ""},
           &R::s},
          {{"solver", "",
            "back-end of Programs III.2-III.4: lawson (certified bracket; power uses ipopt), ipopt, or csdp (sphere and "
            "ellipse only)",
            {}, {"lawson", "ipopt", "csdp"}, {}, ""},
           &R::solver},
          {{"hover_input", "", "hover input u^h, one value per module, with M_tt u^h = t^h", limits::kHoverInput, {}, {},
            "M_tt+ t^h"},
           &R::hover_input},
          {{"sigma", "variances", "command covariance of eq. (12), SI units squared", limits::kSigma, {}, {},
            "std 10 % of the hover thrust on forces, times |M_to|/|M_th| on torques"},
           &R::sigma},
          {{"max_iterations", "", "iteration limit of Ipopt (also after a Lawson iteration that stopped short)",
            limits::kMaxIter, {}, {"max_iter"}, ""},
           &R::max_iterations},
          {{"lawson_max_iterations", "", "iteration limit of the Lawson iteration, then Ipopt finishes the program",
            limits::kLawsonMaxIter, {}, {"lawson_max_iter"}, ""},
           &R::lawson_max_iterations},
          {{"global_authority", "", "also the exact authority of the reachable set T", {}, {}, {}, ""}, &R::global_authority},
          {{"global_max_seconds", "s", "time budget of the exact global authority (0: none); reached, a certified bracket",
            limits::kGlobalSeconds, {}, {"global_seconds"}, ""},
           &R::global_max_seconds},
          {{"failures", "", "every single rotor failure (and pair when n >= 8), re-optimised by Program III.2", {}, {}, {}, ""},
           &R::failures},
          {{"sweep_points", "", "s values of the sweep of Figs. 8-10, log-spaced 0.01..100", limits::kSweepPoints, {}, {}, ""},
           &R::sweep_points},
      },
      {}};
  return kSchema;
}

AllocateReport allocate(const Configuration& c, const AllocateRequest& q) {
  check_request(q);
  allocation::AllocateOptions ao;
  ao.method = allocation::method_from_string(q.method);
  ao.s = q.s;
  if (ao.method == allocation::Method::kEllipse) (void)allocation::ellipse_Qs(q.s);  // validates s
  ao.program.solver = allocation::backend_from_string(q.solver);
  ao.program.max_iterations = q.max_iterations;
  ao.program.lawson_max_iterations = q.lawson_max_iterations;
  if (const std::string why = ao.program.validate(); !why.empty()) throw InputError("--max-iter: " + why);
  ao.sigma = q.sigma;
  AllocateReport out{c.name(), q, allocation::prepare(allocation::make_problem(c, q.hover_input)), {}, {}, {}, {}};
  const allocation::PreparedProblem& p = out.problem;
  out.summary = allocation::allocate(p, ao);
  const auto& r = out.summary.result;
  if (r.status == SolveStatus::kInfeasible)
    throw InfeasibleError("allocate --method " + q.method + ": " + r.solver + " reports the program infeasible (" +
                          r.solver_status + ")");
  if (r.status == SolveStatus::kLimit || r.status == SolveStatus::kFailure)
    throw SolverError("allocate --method " + q.method + ": " + r.solver + " status " + r.solver_status +
                      (r.message.empty() ? "" : " (" + r.message + ")"),
                      r.status, r.solver_status);
  if (q.global_authority) {
    allocation::ZonotopeOptions zo;
    zo.max_seconds = q.global_max_seconds;
    zo.progress = q.global_progress;
    zo.cancel = q.cancel;
    out.global = allocation::global_authority(p, zo);
    if (out.global->status == SolveStatus::kInterrupted) return out;
  }
  if (q.failures) {
    allocation::FailureOptions fo;
    fo.program = ao.program;
    out.failures = allocation::rotor_failures(p, fo);
  }
  if (!q.sweep_dir.empty()) {
    allocation::SweepOptions so;
    so.points = q.sweep_points;
    so.program = ao.program;
    so.sigma = out.summary.sigma;
    if (const std::string why = so.validate(); !why.empty()) throw InputError("--sweep-points: " + why);
    const allocation::SweepData sweep = allocation::allocation_sweep(p, so);
    allocation::write_sweep(sweep, q.sweep_dir);
    render::write_sweep_pictures(sweep, q.sweep_dir, c.name());
    out.sweep_files = {"fig8_authority.csv", "fig8_authority.svg", "fig8_authority.png",
                       "fig9_power.csv",     "fig9_power.svg",     "fig9_power.png",
                       "fig10_sets.json",    "fig10_reachable.svg", "fig10_reachable.png"};
  }
  return out;
}

namespace {

nlohmann::json failures_json(const std::vector<allocation::FailureCase>& fails) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& f : fails)
    a.push_back({{"failed", f.failed}, {"dof", f.dof}, {"hover_feasible", f.hover_feasible},
                 {"reoptimised", f.reoptimised}, {"sphere_radius", num(f.sphere_radius)},
                 {"global_sphere_radius", num(f.global_sphere_radius)}, {"authority", authority_json(f.authority)},
                 {"status", to_string(f.status)}, {"message", f.message}});
  return a;
}

}  // namespace

nlohmann::json to_json(const AllocateReport& rep) {
  const auto& p = rep.problem;
  const auto& s = rep.summary;
  const auto& r = s.result;
  nlohmann::json j = {
      {"name", rep.name},
      {"method", rep.request.method},
      {"dof", p.rank},
      {"allocation_matrix", matrix_json(r.C)},
      {"projector", matrix_json(p.H)},
      {"hover_input", vector_json(p.u_h)},
      {"radius", num(s.radius)},
      {"authority", authority_json(s.authority)},
      {"max_avg_power", num(s.max_avg_power)},
      {"solver", {{"name", r.solver}, {"status", to_string(r.status)}, {"solver_status", r.solver_status},
                  {"seconds", r.seconds}, {"iterations", r.iterations}, {"gap", num(r.gap)}}},
      {"fact_iii1", {{"allocation_residual", r.proper.allocation_residual},
                     {"proper_residual", r.proper.proper_residual}}},
      {"sigma", matrix_json(s.sigma)},
      {"units", {{"thrust", "N"}, {"torque", "N m"},
                 {"max_avg_power", "E|u|^1.5: average module power / power at u = 1"}}},
  };
  if (s.method == allocation::Method::kEllipse) j["s"] = rep.request.s;
  nlohmann::json global = nullptr, ratio = nullptr;
  // A run stopped by its time budget reports the certified bracket: the lower bound here (with
  // exact = false) and the upper bound under global_authority_upper.
  const bool interrupted = rep.global && rep.global->status == SolveStatus::kInterrupted;
  const bool bracket = rep.global && rep.global->is_bracket();
  if (interrupted) j["interrupted"] = true;  // Ctrl-C: the bracket so far; failures and sweep skipped
  if (bracket) {
    j["global_authority_upper"] = authority_json(rep.global->upper);
    j["global_authority_upper"]["sphere"] = rep.global->sphere_upper;
  }
  if (rep.global && rep.global->usable()) {
    global = authority_json(rep.global->authority);
    global["sphere"] = rep.global->sphere_radius;
    global["exact"] = rep.global->status == SolveStatus::kOptimal;
    global["seconds"] = rep.global->seconds;
    ratio = nlohmann::json::object();
    for (int k = 0; k < allocation::kNumSubspaces; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double g = rep.global->authority.radius[kk];
      ratio[allocation::subspace_names()[kk]] = g > 0.0 ? num(s.authority.radius[kk] / g) : nlohmann::json(nullptr);
    }
  }
  j["global_authority"] = global;
  j["authority_ratio"] = ratio;
  if (rep.request.failures) j["failures"] = failures_json(rep.failures);
  if (!rep.request.sweep_dir.empty())
    j["sweep"] = {{"dir", rep.request.sweep_dir}, {"points", rep.request.sweep_points}, {"files", rep.sweep_files}};
  return j;
}

}  // namespace dodeca::api
