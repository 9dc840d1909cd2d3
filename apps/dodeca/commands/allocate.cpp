// `dodeca allocate CONFIG`: allocation matrices of Section III (DESIGN §6).

#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/allocation/allocate.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

struct AllocateCli {
  ConfigArgs config;
  std::string method = "sphere";
  double s = 1.0;
  std::string solver = "ipopt";
  std::vector<double> hover_input;
  std::vector<double> sigma;
  int max_iter = 1000;
  bool json = false;
};

/// A finite number, or null (JSON has no infinity and we never print NaN).
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json authority_json(const allocation::Authority& a) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < allocation::kNumSubspaces; ++k)
    j[allocation::subspace_names()[static_cast<std::size_t>(k)]] = num(a.radius[static_cast<std::size_t>(k)]);
  return j;
}

Matrix6 sigma_from_list(const std::vector<double>& v) {
  Matrix6 S = Matrix6::Zero();
  if (v.size() == 6) {
    for (int i = 0; i < 6; ++i) S(i, i) = v[static_cast<std::size_t>(i)];
  } else if (v.size() == 36) {
    for (int i = 0; i < 36; ++i) S(i / 6, i % 6) = v[static_cast<std::size_t>(i)];
  } else {
    throw InputError("--sigma: expected 6 variances (diagonal) or 36 entries (row-major 6x6), got " +
                     std::to_string(v.size()) + " numbers");
  }
  return S;
}

void run(const AllocateCli& o, ExitCode* code) {
  allocation::AllocateOptions ao;
  ao.method = allocation::method_from_string(o.method);
  ao.s = o.s;
  if (ao.method == allocation::Method::kEllipse) (void)allocation::ellipse_Qs(o.s);  // validates s
  ao.program.solver = allocation::backend_from_string(o.solver);
  ao.program.max_iterations = o.max_iter;
  if (const std::string why = ao.program.validate(); !why.empty()) throw InputError("--max-iter: " + why);
  if (!o.sigma.empty()) ao.sigma = sigma_from_list(o.sigma);
  const Configuration c = load_config_args(o.config);
  std::optional<VectorX> uh;
  if (!o.hover_input.empty()) uh = Eigen::Map<const VectorX>(o.hover_input.data(), static_cast<Eigen::Index>(o.hover_input.size()));
  const allocation::PreparedProblem p = allocation::prepare(allocation::make_problem(c, uh));
  const allocation::AllocationSummary s = allocation::allocate(p, ao);
  const auto& r = s.result;
  const std::string status = to_string(r.status);
  if (r.status == SolveStatus::kInfeasible) {
    throw InfeasibleError("allocate --method " + o.method + ": " + r.solver + " reports the program infeasible (" +
                          r.solver_status + ")");
  }
  if (r.status == SolveStatus::kLimit || r.status == SolveStatus::kFailure) {
    throw SolverError("allocate --method " + o.method + ": " + r.solver + " status " + r.solver_status +
                      (r.message.empty() ? "" : " (" + r.message + ")"));
  }
  if (o.json) {
    nlohmann::json j = {
        {"name", c.name()},
        {"method", o.method},
        {"dof", p.rank},
        {"allocation_matrix", to_json(r.C)},
        {"projector", to_json(p.H)},
        {"hover_input", to_json_vector(p.u_h)},
        {"radius", num(s.radius)},
        {"authority", authority_json(s.authority)},
        {"max_avg_power", num(s.max_avg_power)},
        {"solver", {{"name", r.solver}, {"status", status}, {"solver_status", r.solver_status},
                    {"seconds", r.seconds}, {"iterations", r.iterations}, {"gap", num(r.gap)}}},
        {"fact_iii1", {{"allocation_residual", r.proper.allocation_residual},
                       {"proper_residual", r.proper.proper_residual}}},
        {"sigma", to_json(s.sigma)},
        {"units", {{"thrust", "N"}, {"torque", "N m"},
                   {"max_avg_power", "E|u|^1.5: average module power / power at u = 1"}}},
    };
    if (ao.method == allocation::Method::kEllipse) j["s"] = o.s;
    print_json(j);
  } else {
    std::cout << c.name() << ": " << p.rank << "DOF, method " << o.method;
    if (ao.method == allocation::Method::kEllipse) std::cout << " (Q_s, s = " << o.s << ")";
    std::cout << ", solver " << r.solver << " [" << r.solver_status << ", " << fmt(r.seconds, 3) << " s]\n"
              << "radius " << fmt(s.radius, 4) << "   max average module power " << fmt(s.max_avg_power, 4)
              << " (units of P at u = 1)   Fact III.1 residuals " << r.proper.allocation_residual << ", "
              << r.proper.proper_residual << "\n\nauthority (N, N m):\n";
    Table t({"thrust_3d", "torque_3d", "fx", "fy", "fz", "tx", "ty", "tz"});
    std::vector<std::string> row;
    for (double v : s.authority.radius) row.push_back(fmt(v, 3));
    t.add_row(row);
    std::cout << t.str() << "\nallocation matrix C (rows: modules; columns fx fy fz tx ty tz) and u^h:\n";
    Table tc({"#", "fx", "fy", "fz", "tx", "ty", "tz", "u_h"});
    for (int i = 0; i < p.n(); ++i) {
      std::vector<std::string> rr{std::to_string(i)};
      for (int k = 0; k < 6; ++k) rr.push_back(fmt(r.C(i, k), 5));
      rr.push_back(fmt(p.u_h(i), 4));
      tc.add_row(rr);
    }
    std::cout << tc.str();
  }
  *code = ExitCode::kOk;
}

void setup(CLI::App& app, ExitCode* code) {
  auto o = std::make_shared<AllocateCli>();
  auto* cmd = app.add_subcommand(
      "allocate",
      "Compute a proper control allocation matrix C (Section III): pinv = Moore-Penrose inverse (Fact III.2); "
      "sphere = largest sphere of actuation vectors around hover (Program III.2); ellipse = largest ellipse "
      "Q_s = diag(I/s, s I) (Program III.3, Section III.C); power = minimal maximum average module power "
      "(Program III.4, eq. 15). Commands are allocated as u = u^h + C (t - t^h). Reports radius, the "
      "closed-form authority (largest feasible ball of thrust_3d, torque_3d and each axis, N and N m) and "
      "max_avg_power (E|u|^1.5, units of the power at u = 1). Exit 3 if the vehicle cannot hover or the "
      "program is infeasible, 4 on a solver failure or limit.");
  add_config_args(cmd, o->config);
  cmd->add_option("--method", o->method, "pinv | sphere | ellipse | power (default sphere)");
  cmd->add_option("--s", o->s, "ellipse parameter s > 0 of Q_s (default 1; thrust N vs torque N m weighting)");
  cmd->add_option("--solver", o->solver, "ipopt (default) | csdp (conic back-end; sphere and ellipse only)");
  cmd->add_option("--hover-input", o->hover_input,
                  "hover input u^h, n comma-separated values with M_tt u^h = t^h (default M_tt+ t^h)")
      ->delimiter(',');
  cmd->add_option("--sigma", o->sigma,
                  "command covariance (eq. 12): 6 variances or 36 entries row-major, SI units squared "
                  "(default: std 10% of the hover thrust on forces, times the arm |M_to|/|M_th| on torques)")
      ->delimiter(',');
  cmd->add_option("--max-iter", o->max_iter, "solver iteration limit (default 1000)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("allocate", setup);

}  // namespace
}  // namespace dodeca::cli
