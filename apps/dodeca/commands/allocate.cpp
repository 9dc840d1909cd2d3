// `dodeca allocate CONFIG`: allocation matrices of Section III (docs/cli.md).

#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/allocation/allocate.hpp"
#include "dodeca/allocation/failures.hpp"
#include "dodeca/allocation/sweep.hpp"
#include "dodeca/allocation/zonotope.hpp"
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
  bool failures = false;
  std::string sweep_dir;
  int sweep_points = 41;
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
  const allocation::GlobalAuthority ga = allocation::global_authority(p);
  nlohmann::json global = nullptr, ratio = nullptr;
  if (ga.status == SolveStatus::kOptimal) {
    global = authority_json(ga.authority);
    global["sphere"] = ga.sphere_radius;
    ratio = nlohmann::json::object();
    for (int k = 0; k < allocation::kNumSubspaces; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double g = ga.authority.radius[kk];
      ratio[allocation::subspace_names()[kk]] = g > 0.0 ? num(s.authority.radius[kk] / g) : nlohmann::json(nullptr);
    }
  }
  std::vector<allocation::FailureCase> fails;
  if (o.failures) {
    allocation::FailureOptions fo;
    fo.program = ao.program;
    fails = allocation::rotor_failures(p, fo);
  }
  nlohmann::json sweep = nullptr;
  if (!o.sweep_dir.empty()) {
    allocation::SweepOptions so;
    so.points = o.sweep_points;
    so.program = ao.program;
    so.sigma = s.sigma;
    if (const std::string why = so.validate(); !why.empty()) throw InputError("--sweep-points: " + why);
    const allocation::SweepData sd = allocation::allocation_sweep(p, so);
    allocation::write_sweep(sd, o.sweep_dir, c.name());
    sweep = {{"dir", o.sweep_dir}, {"points", so.points},
             {"files", {"fig8_authority.csv", "fig8_authority.svg", "fig8_authority.png", "fig9_power.csv",
                        "fig9_power.svg", "fig9_power.png", "fig10_sets.json", "fig10_reachable.svg",
                        "fig10_reachable.png"}}};
  }
  auto failures_json = [&] {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& f : fails)
      a.push_back({{"failed", f.failed}, {"dof", f.dof}, {"hover_feasible", f.hover_feasible},
                   {"reoptimised", f.reoptimised}, {"sphere_radius", num(f.sphere_radius)},
                   {"global_sphere_radius", num(f.global_sphere_radius)}, {"authority", authority_json(f.authority)},
                   {"status", to_string(f.status)}, {"message", f.message}});
    return a;
  };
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
    j["global_authority"] = global;
    j["authority_ratio"] = ratio;
    if (o.failures) j["failures"] = failures_json();
    if (!o.sweep_dir.empty()) j["sweep"] = sweep;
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
    if (ga.status == SolveStatus::kOptimal) {
      std::cout << "\nglobal reachable set T (ideal real-time allocation, exact):\n";
      Table tg({"thrust_3d", "torque_3d", "fx", "fy", "fz", "tx", "ty", "tz"});
      std::vector<std::string> g;
      for (double v : ga.authority.radius) g.push_back(fmt(v, 3));
      tg.add_row(g);
      std::cout << tg.str();
    }
    if (o.failures) {
      std::cout << "\nrotor failures (re-optimised by Program III.2):\n";
      Table tf({"failed", "dof", "hover", "sphere radius", "global radius", "torque_3d", "fz"});
      for (const auto& f : fails) {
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
