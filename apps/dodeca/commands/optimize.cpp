// `dodeca optimize`: configuration optimisation (Section V): heuristic search or the MIP of
// Program V.1, with every result re-checked outside the model.

#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "command_registry.hpp"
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
  int modules = 12;
  int dof = 6;
  std::string objective = "torque";
  std::string method = "search";
  double time_limit = 60.0;
  int threads = 2;
  unsigned long long seed = 1;
  long long iterations = 200000;
  int rounds = 0;  ///< not given: 0 (until --time-limit) unless --iterations is given (then 1)
  bool rounds_given = false;
  bool iterations_given = false;
  std::vector<std::string> min_authority;
  int layers = 0;
  bool no_wake = false;
  std::string hover = "min-norm";
  double s = 1.0;
  int graph_radius = 1;
  long long node_limit = 0;
  int root_cut_passes = api::OptimizeRequest{}.root_cut_passes;
  long long start_samples = 0;
  double warm_start = -1.0;  ///< seconds of search before the MIP (−1: kWarmStartShare of the limit)
  double max_hover_deflection = 0.0;  ///< λ of eqs. (40)–(44), metres (0: off)
  std::string start;                  ///< a starting configuration (built-in or file), or empty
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
  o << "  " << (p.phase == "mip" || p.phase == "certify" ? "nodes " : "evaluations ") << p.nodes << "\n";
  std::cerr << o.str();
}

api::OptimizeRequest request_of(const OptimizeCli& o) {
  api::OptimizeRequest q;
  q.modules = o.modules;
  q.dof = o.dof;
  q.objective = o.objective;
  q.method = o.method;
  q.time_limit = o.time_limit;
  q.threads = o.threads;
  q.seed = o.seed;
  q.iterations = o.iterations;
  q.rounds = api::rounds_or_default(o.rounds_given ? std::optional<int>(o.rounds) : std::nullopt, o.iterations_given);
  for (const auto& kv : o.min_authority) q.min_authority.push_back(api::parse_min_authority(kv));
  q.layers = o.layers;
  q.wake = !o.no_wake;
  q.hover = o.hover;
  q.s = o.s;
  q.graph_radius = o.graph_radius;
  q.node_limit = o.node_limit;
  q.root_cut_passes = o.root_cut_passes;
  q.start_samples = o.start_samples;
  q.warm_start = o.warm_start;
  q.max_hover_deflection = o.max_hover_deflection;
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
      "bound over every lattice animal and rotor/spin choice of up to 7 modules that proves the optimum (status "
      "optimal, gap <= 1e-6) or reports the proven bound at --time-limit (torque or thrust, the search's hover "
      "input). Objectives: torque (Program V.1: "
      "largest torque ball around hover, Program III.3, N m), thrust (N), ellipse (Q_s, --s), sigma1 and sigma2 "
      "(structure, minimised), power (hover power sum (u^h)^1.5, minimised). The result is re-checked outside the "
      "model. Exit 3 if infeasible, 4 if the time limit ends with nothing found.");
  cmd->add_option("--modules", o->modules, "number of modules N (1..100, default 12)");
  cmd->add_option("--dof", o->dof, "required DOF = rank M_tt: 4, 5 or 6 (default 6)");
  cmd->add_option("--objective", o->objective, "torque | thrust | ellipse | sigma1 | sigma2 | power (default torque)");
  cmd->add_option("--method", o->method, "search (default) | mip | certify");
  cmd->add_option("--time-limit", o->time_limit, "wall-clock limit in seconds (default 60)");
  cmd->add_option("--threads", o->threads, "worker threads of the search, also the MIP's warm start (default 2; the result depends on seed, threads and iterations, not on the machine); Cbc itself runs on one thread; certify: threads exploring the animals (one shared incumbent)");
  cmd->add_option("--seed", o->seed, "random seed of the search (default 1)")->check(non_negative_integer());
  cmd->add_option("--iterations", o->iterations,
                  "annealing iterations per thread and round (default 200000: about 5-10 s for n = 12 on one core); "
                  "given, the search runs --rounds rounds (default 1) and is reproducible")
      ->each([o](const std::string&) { o->iterations_given = true; });
  cmd->add_option("--rounds", o->rounds,
                  "search rounds of --iterations per thread, each restarting the chains (fresh, or continuing an earlier result) "
                  "(0..1000000; 0: until --time-limit; default: 0 without --iterations, 1 with it)")
      ->each([o](const std::string&) { o->rounds_given = true; });
  cmd->add_option("--min-authority", o->min_authority,
                  "AXIS=VALUE lower bound on the Moore-Penrose authority (thrust_3d, torque_3d, fx..tz; N, N m); "
                  "repeatable");
  cmd->add_option("--layers", o->layers, "at most L layers (default: no limit)");
  cmd->add_flag("--no-wake", o->no_wake, "allow modules in the wake of others (eq. 38 off)");
  cmd->add_option("--hover-input", o->hover, "min-norm (u^h = M_tt+ t^h, default) | uniform (u^h = u 1)");
  cmd->add_option("--s", o->s, "s of the ellipse objective Q_s (default 1)");
  cmd->add_option("--graph-radius", o->graph_radius, "MIP sites: G_k with k = this, plus the warm start's sites (default 1; the LP of G_2 for "
                  "n = 12 takes longer than a 60 s limit allows)");
  cmd->add_option("--node-limit", o->node_limit,
                  "MIP: stop Cbc after this many branch-and-bound nodes (0..2000000000, default 0: none); with a "
                  "large --time-limit the run no longer depends on the machine's speed");
  cmd->add_option("--root-cut-passes", o->root_cut_passes,
                  "MIP: before Cbc, refine the root LP by at most this many passes of cone tangent cuts (each pass's "
                  "LP value is a bound; 0..1000000, default 400, 0: off)");
  cmd->add_option("--start-samples", o->start_samples,
                  "MIP: the C3v-symmetric fallback start samples at most this many configurations (default 0: "
                  "only its share of the warm-start time)");
  cmd->add_option("--warm-start", o->warm_start,
                  "MIP: seconds of the search (uniform hover input, same constraints) run first; its best is "
                  "Cbc's first incumbent; certify: the same with the request's own hover input, its best the branch "
                  "and bound's first incumbent; counted in --time-limit (default 25% of it, 0: off)");
  cmd->add_option("--max-hover-deflection", o->max_hover_deflection,
                  "structural constraint of eqs. (40)-(44), ||K+ c||_2 <= M metres (all 6 DOF of every joint) with K the "
                  "frame stiffness and c the hover load (module thrust, drag torque and weight on the 20 vertex joints) "
                  "at the uniform hover input (mip) or the programs' hover input (search: min-norm, or uniform with "
                  "--hover-input uniform); the result's deflection is recomputed by the structure library (default 0: off)");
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
