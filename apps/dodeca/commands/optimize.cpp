// `dodeca optimize`: configuration optimisation (Section V): heuristic search or the MIP of
// Program V.1, with every result re-checked outside the model.

#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "schema_options.hpp"
#include "optimize_hook.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/api/optimize.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {

OptimizeHook& optimize_hook() {
  static OptimizeHook hook;
  return hook;
}

namespace {

struct OptimizeCli {
  SchemaOptions<api::OptimizeRequest> options;  ///< every computation option (api::optimize_schema)
  std::string start;                            ///< a starting configuration (built-in or file), or empty
  std::string output;
  bool json = false;
  bool quiet = false;
};

using api::plain;

void print_progress(const optimize::Progress& p) {
  std::ostringstream o;
  o << "[optimize " << p.phase << "] " << fmt(p.seconds, 1) << " s";
  o << "  incumbent " << (p.has_incumbent ? fmt(p.incumbent, 4) : std::string("-"));
  if (p.has_bound) o << "  bound " << fmt(p.bound, 4);
  if (p.has_incumbent && p.has_bound) o << "  gap " << fmt(100.0 * p.gap, 2) << "%";
  if (p.first_pass_done >= 0.0) o << "  first pass " << fmt(100.0 * p.first_pass_done, 1) << "%";
  if (p.fraction_done >= 0.0) o << "  animals " << fmt(100.0 * p.fraction_done, 1) << "% done";
  o << "  " << (p.phase == "mip" || p.phase == "certify" ? "nodes " : "evaluations ") << p.nodes << "\n";
  std::cerr << o.str();
}

api::OptimizeRequest request_of(const OptimizeCli& o) {
  api::OptimizeRequest q;
  o.options.apply(q);
  q.cancel = interrupt_token();
  if (!o.start.empty()) {
    const auto& map = optimize_hook().start_path;
    const Configuration start = load_config(map ? map(o.start) : o.start);
    q.start = start.modules();
    q.params = start.params();
  }
  if (optimize_hook().prepare) optimize_hook().prepare(q);
  return q;
}

void print_human(const api::OptimizeReport& r, const std::string& output) {
  const auto& q = r.request;
  const Configuration& c = *r.config;
  std::cout << "optimize " << q.modules << " modules, " << q.dof << "DOF, objective " << q.objective << " ("
            << q.method << "): " << to_string(r.status) << "\n";
  Table t({"value", "bound", "gap", "seconds", "recheck value", "agrees"});
  t.add_row({fmt(r.score.value, 6), std::isfinite(r.bound) ? fmt(r.bound, 6) : "-",
             std::isfinite(r.gap) ? fmt(100.0 * r.gap, 3) + "%" : "-", fmt(r.seconds, 2),
             fmt(r.recheck.verification.value, 6), r.recheck.agrees ? "yes" : "NO"});
  std::cout << t.str() << "\n";
  if (q.max_hover_deflection > 0.0)
    std::cout << "hover deflection ||K+ c||_2 (structure library): "
              << (std::isfinite(r.hover_deflection) ? plain(r.hover_deflection) + " m" : std::string("-"))
              << " (limit " << plain(q.max_hover_deflection) << " m)\n\n";
  Table m({"#", "lattice", "rotor", "tilt_deg", "spin"});
  for (int i = 0; i < c.size(); ++i) {
    const auto& s = c.modules()[static_cast<std::size_t>(i)];
    std::ostringstream l;
    l << "(" << s.lattice[0] << ", " << s.lattice[1] << ", " << s.lattice[2] << ")";
    m.add_row({std::to_string(i), l.str(), std::to_string(s.rotor),
               fmt(std::acos(std::min(1.0, c.rotor(i).z())) * 180.0 / 3.14159265358979323846, 2),
               s.spin == Spin::kCW ? "cw" : "ccw"});
  }
  std::cout << m.str();
  if (!output.empty()) std::cout << "wrote " << output << "\n";
}

void run(const OptimizeCli& o, ExitCode* code) {
  api::refuse_input_as_output(api::ConfigSource{o.start, {}, tol::kRotorMatchDeg}, "-o", o.output);
  const api::OptimizeRequest q = request_of(o);
  const bool primary = optimize_hook().primary;
  const optimize::ProgressCallback progress = o.quiet || !primary ? optimize::ProgressCallback{} : print_progress;
  api::OptimizeReport r = api::optimize(q, progress);
  if (optimize_hook().finish) optimize_hook().finish(r);
  if (!primary) {
    *code = r.best.empty() && r.status == SolveStatus::kInterrupted ? ExitCode::kInterrupted : ExitCode::kOk;
    return;
  }
  if (!o.quiet) {
    if (r.extra.contains("warm_start")) {
      const auto& ws = r.extra["warm_start"];
      const std::string tag = "[optimize " + q.method + "] ";
      if (ws.contains("fallback")) std::cerr << tag << ws["fallback"].get<std::string>() << "\n";
      if (ws["seconds"].get<double>() > 0.0) std::cerr << tag << "warm start: " << ws["message"].get<std::string>() << "\n";
    }
    std::cerr << "[optimize] done: " << to_string(r.status) << ", value " << (r.best.empty() ? "-" : fmt(r.score.value, 6));
    if (std::isfinite(r.bound)) std::cerr << ", bound " << fmt(r.bound, 6) << ", gap " << fmt(100.0 * r.gap, 3) << "%";
    std::cerr << ", " << fmt(r.seconds, 2) << " s\n";
  }
  if (r.best.empty()) {
    if (r.status != SolveStatus::kInterrupted) throw SolverError("optimize: " + r.message);
    std::cerr << "dodeca: interrupted: optimize: " << r.message << "\n";
    *code = ExitCode::kInterrupted;
    return;
  }
  if (!o.output.empty()) save_config_file(*r.config, o.output);
  if (o.json) {
    nlohmann::json j = api::to_json(r);
    if (!o.output.empty()) j["output"] = o.output;
    print_json(j);
  } else {
    print_human(r, o.output);
  }
  *code = (r.status == SolveStatus::kLimit || r.status == SolveStatus::kFeasible || r.status == SolveStatus::kOptimal)
              ? ExitCode::kOk
              : exit_code_for(r.status);
}

void setup(CLI::App& app, ExitCode* code) {
  auto o = std::make_shared<OptimizeCli>();
  auto* cmd = app.add_subcommand(
      "optimize",
      "Optimise a configuration of N modules (Section V). --method search: multi-threaded simulated annealing over "
      "valid configurations (seeded, reproducible), every candidate scored exactly; --method mip: the mixed-integer "
      "model of Program V.1 solved with Cbc (tangent cuts for the cones, one branch and bound; torque objective, "
      "uniform hover input, sites within --graph-radius hops of a root module); --method certify: a branch and "
      "bound over every lattice animal and rotor/spin choice that proves the optimum (status optimal, gap <= 1e-6) "
      "or reports the proven bound at --time-limit (torque or thrust, the search's hover input); above 8 modules "
      "the search's best with a bound that needs no animal (status limit). Objectives: torque (Program V.1: "
      "largest torque ball around hover, Program III.3, N m), thrust (N), ellipse (Q_s, --s), sigma1 and sigma2 "
      "(structure, minimised), power (hover power sum (u^h)^1.5, minimised). The result is re-checked outside the "
      "model. Exit 3 if infeasible, 4 if the time limit ends with nothing found.");
  o->options.add(cmd, api::optimize_schema());
  cmd->add_option("--start", o->start,
                  "start from this configuration (built-in name or file with --modules modules): the search's "
                  "chains start there, the MIP takes it as its first incumbent; its module parameters are used");
  cmd->add_option("-o,--output", o->output, "write the best configuration (configuration file format)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_flag("--quiet", o->quiet, "no progress lines on stderr");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("optimize", setup);

}  // namespace
}  // namespace dodeca::cli
