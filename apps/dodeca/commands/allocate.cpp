// `dodeca allocate CONFIG`: allocation matrices of Section III (docs/cli.md).

#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "schema_options.hpp"
#include "command_registry.hpp"
#include "dodeca/api/allocate.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

struct AllocateCli {
  ConfigArgs config;
  SchemaOptions<api::AllocateRequest> options;  ///< every computation option (api::allocate_schema)
  bool json = false;
  std::string sweep_dir;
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
  if (rep.request.failures) {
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
  o.options.apply(q);
  q.global_progress = stderr_progress("global authority", "generator subsets");
  q.cancel = interrupt_token();
  q.sweep_dir = o.sweep_dir;
  const Configuration c = load_config_args(o.config);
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
  o->options.add(cmd, api::allocate_schema());
  cmd->add_option("--sweep", o->sweep_dir,
                  "write the data and pictures of Figs. 8-10 into this folder (s-sweep of C_s, power curve, "
                  "reachable sets for s = 0.1, 1, 10 and of T)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("allocate", setup);

}  // namespace
}  // namespace dodeca::cli
