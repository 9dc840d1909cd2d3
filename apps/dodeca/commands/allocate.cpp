// `dodeca allocate CONFIG`: allocation matrices of Section III (docs/cli.md).

#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/api/allocate.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

struct AllocateCli {
  ConfigArgs config;
  std::string method = "sphere";
  double s = 1.0;
  std::string solver = "lawson";
  double global_seconds = 0.0;
  std::vector<double> hover_input;
  std::vector<double> sigma;
  int max_iter = 1000;
  int lawson_max_iter = 5000;
  bool json = false;
  bool failures = false;
  std::string sweep_dir;
  int sweep_points = 41;
};

void print_human(const api::AllocateReport& rep) {
  const auto& p = rep.problem;
  const auto& s = rep.summary;
  const auto& r = s.result;
  const auto& o = rep.request;
  std::cout << rep.name << ": " << p.rank << "DOF, method " << o.method;
  if (s.method == allocation::Method::kEllipse) std::cout << " (Q_s, s = " << o.s << ")";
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
  if (rep.global && rep.global->usable()) {
    std::cout << "\nglobal reachable set T (ideal real-time allocation, "
              << (rep.global->status == SolveStatus::kOptimal ? "exact" : "certified lower bound: " + rep.global->message)
              << "):\n";
    Table tg({"thrust_3d", "torque_3d", "fx", "fy", "fz", "tx", "ty", "tz"});
    std::vector<std::string> g;
    for (double v : rep.global->authority.radius) g.push_back(fmt(v, 3));
    tg.add_row(g);
    std::cout << tg.str();
  }
  if (o.failures) {
    std::cout << "\nrotor failures (re-optimised by Program III.2):\n";
    Table tf({"failed", "dof", "hover", "sphere radius", "global radius", "torque_3d", "fz"});
    for (const auto& f : rep.failures) {
      std::string who;
      for (int i : f.failed) who += (who.empty() ? "" : ",") + std::to_string(i);
      tf.add_row({who, std::to_string(f.dof), f.hover_feasible ? "yes" : "no", fmt(f.sphere_radius, 3),
                  fmt(f.global_sphere_radius, 3), fmt(f.authority[allocation::Subspace::kTorque3d], 3),
                  fmt(f.authority[allocation::Subspace::kFz], 3)});
    }
    std::cout << tf.str();
  }
  if (!o.sweep_dir.empty()) std::cout << "\nfigures 8-10 data and pictures written to " << o.sweep_dir << "\n";
}

void run(const AllocateCli& o, ExitCode* code) {
  api::AllocateRequest q;
  q.method = o.method;
  q.s = o.s;
  q.solver = o.solver;
  q.max_iterations = o.max_iter;
  q.lawson_max_iterations = o.lawson_max_iter;
  q.global_max_seconds = o.global_seconds;
  q.global_progress = stderr_progress("global authority", "generator subsets");
  q.cancel = interrupt_token();
  if (!o.sigma.empty()) q.sigma = api::sigma_from_list(o.sigma);
  q.failures = o.failures;
  q.sweep_dir = o.sweep_dir;
  q.sweep_points = o.sweep_points;
  const Configuration c = load_config_args(o.config);
  if (!o.hover_input.empty())
    q.hover_input = Eigen::Map<const VectorX>(o.hover_input.data(), static_cast<Eigen::Index>(o.hover_input.size()));
  const api::AllocateReport rep = api::allocate(c, q);
  if (o.json) {
    print_json(api::to_json(rep));
  } else {
    print_human(rep);
  }
  const bool interrupted = rep.global && rep.global->status == SolveStatus::kInterrupted;
  if (interrupted) std::cerr << "dodeca allocate: interrupted; the output is partial (" << rep.global->message << ")\n";
  *code = interrupted ? ExitCode::kInterrupted : ExitCode::kOk;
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
  cmd->add_option("--solver", o->solver,
                  "lawson (default: certified bracket of the optimum, Programs III.2/III.3; power uses ipopt) | "
                  "ipopt | csdp (conic back-end; sphere and ellipse only)");
  cmd->add_option("--global-seconds", o->global_seconds,
                  "time budget of the exact global authority (0 = none, the default; progress is shown on stderr "
                  "after 1 s); when reached, a certified bracket is reported (global_authority = lower bound, "
                  "global_authority_upper)");
  cmd->add_option("--hover-input", o->hover_input,
                  "hover input u^h, n comma-separated values with M_tt u^h = t^h (default M_tt+ t^h)")
      ->delimiter(',');
  cmd->add_option("--sigma", o->sigma,
                  "command covariance (eq. 12): 6 variances or 36 entries row-major, SI units squared "
                  "(default: std 10% of the hover thrust on forces, times the arm |M_to|/|M_th| on torques)")
      ->delimiter(',');
  cmd->add_option("--max-iter", o->max_iter,
                  "iteration limit of Ipopt (default 1000; also the Ipopt stage after a Lawson iteration that stopped "
                  "short; CSDP keeps its built-in limit)");
  cmd->add_option("--lawson-max-iter", o->lawson_max_iter,
                  "iteration limit of the Lawson iteration (default 5000); reached, Ipopt finishes the program "
                  "(should Ipopt fail, the certified Lawson bracket is reported, status limit)");
  cmd->add_flag("--failures", o->failures,
                "analyse every single rotor failure (and every pair when n >= 8): DOF, hover feasibility, "
                "authority after re-optimising Program III.2, exact global authority");
  cmd->add_option("--sweep", o->sweep_dir,
                  "write the data and pictures of Figs. 8-10 into this folder (s-sweep of C_s, power curve, "
                  "reachable sets for s = 0.1, 1, 10 and of T)");
  cmd->add_option("--sweep-points", o->sweep_points, "number of s values of the sweep, log-spaced 0.01..100 (default 41)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("allocate", setup);

}  // namespace
}  // namespace dodeca::cli
