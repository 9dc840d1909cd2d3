// `dodeca optimize`: configuration optimisation (Section V): heuristic search or the MIP of
// Program V.1, with every result re-checked outside the model.

#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/optimize/mip.hpp"
#include "dodeca/optimize/search.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

/// Relative agreement required between the reported value and the allocation library's
/// recomputation (Ipopt at its default tolerance vs the Lawson bracket at 1e-10): Ipopt's
/// interior point stops about 1e-6 short of the optimum on n = 100 (measured 1.1e-6).
constexpr double kRecheckRelative = 1e-5;
/// Default share of --time-limit spent in the search that warm-starts --method mip.
constexpr double kWarmStartShare = 0.25;
/// Least time given to the symmetric-start sampler when the search used up the warm-start share.
constexpr double kMinSymmetricSeconds = 2.0;

struct OptimizeCli {
  int modules = 12;
  int dof = 6;
  std::string objective = "torque";
  std::string method = "search";
  double time_limit = 60.0;
  int threads = 2;
  unsigned long long seed = 1;
  long long iterations = 200000;
  std::vector<std::string> min_authority;
  int layers = 0;
  bool no_wake = false;
  std::string hover = "min-norm";
  double s = 1.0;
  int graph_radius = 1;
  double warm_start = -1.0;  ///< seconds of search before the MIP (−1: kWarmStartShare of the limit)
  double max_hover_deflection = 0.0;  ///< λ of eqs. (40)–(44), metres (0: off)
  std::string output;
  bool json = false;
  bool quiet = false;
};

/// A number as the user would write it (shortest round-trip-ish form, no trailing zeros).
std::string plain(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

optimize::MinAuthority parse_min_authority(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw InputError("--min-authority " + kv + ": expected AXIS=VALUE (e.g. tz=2.5)");
  const std::string axis = kv.substr(0, eq), value = kv.substr(eq + 1);
  optimize::MinAuthority m;
  bool found = false;
  for (int k = 0; k < allocation::kNumSubspaces; ++k)
    if (axis == allocation::subspace_names()[static_cast<std::size_t>(k)]) {
      m.axis = static_cast<allocation::Subspace>(k);
      found = true;
    }
  if (!found)
    throw InputError("--min-authority " + kv + ": unknown axis '" + axis +
                     "' (expected thrust_3d, torque_3d, fx, fy, fz, tx, ty or tz)");
  try {
    std::size_t used = 0;
    m.value = std::stod(value, &used);
    if (used != value.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InputError("--min-authority " + kv + ": '" + value + "' is not a number");
  }
  if (!std::isfinite(m.value) || m.value < 0.0)
    throw InputError("--min-authority " + kv + ": must be finite and >= 0");
  return m;
}

void print_progress(const optimize::Progress& p) {
  std::ostringstream o;
  o << "[optimize " << p.phase << "] " << fmt(p.seconds, 1) << " s";
  o << "  incumbent " << (p.has_incumbent ? fmt(p.incumbent, 4) : std::string("-"));
  if (p.has_bound) o << "  bound " << fmt(p.bound, 4);
  if (p.has_incumbent && p.has_bound) o << "  gap " << fmt(100.0 * p.gap, 2) << "%";
  o << "  " << (p.phase == "mip" ? "nodes " : "evaluations ") << p.nodes << "\n";
  std::cerr << o.str();
}

void run(const OptimizeCli& o, ExitCode* code) {
  optimize::Constraints k;
  k.dof = o.dof;
  k.max_layers = o.layers;
  k.wake = !o.no_wake;
  for (const auto& kv : o.min_authority) k.min_authority.push_back(parse_min_authority(kv));
  if (o.hover == "uniform") {
    k.hover = optimize::HoverMode::kUniform;
  } else if (o.hover != "min-norm") {
    throw InputError("--hover-input: expected min-norm or uniform, got '" + o.hover + "'");
  }
  if (std::string w = k.validate(); !w.empty()) throw InputError(w);
  const optimize::Objective objective = optimize::objective_from_string(o.objective);
  if (o.method != "search" && o.method != "mip")
    throw InputError("--method: expected mip or search, got '" + o.method + "'");
  if (!(std::isfinite(o.max_hover_deflection) && o.max_hover_deflection >= 0.0))
    throw InputError("--max-hover-deflection: must be finite and >= 0 metres (0: off), got " + plain(o.max_hover_deflection));
  if (o.modules < 1 || o.modules > 100) throw InputError("--modules: expected 1..100, got " + std::to_string(o.modules));
  if (!(o.time_limit > 0.0) || !std::isfinite(o.time_limit))
    throw InputError("--time-limit: must be finite and > 0, got " + std::to_string(o.time_limit));
  if (o.threads < 1 || o.threads > 64) throw InputError("--threads: expected 1..64, got " + std::to_string(o.threads));
  const ModuleParams params;
  if (std::string why = optimize::infeasibility_reason(o.modules, k, params); !why.empty())
    throw InfeasibleError("optimize: infeasible request: " + why);
  optimize::ScoreOptions so;
  so.ellipse_s = o.s;
  const optimize::ProgressCallback progress = o.quiet ? optimize::ProgressCallback{} : print_progress;

  SolveStatus status = SolveStatus::kFailure;
  std::string message;
  std::vector<ModuleSpec> best;
  optimize::Score sc;
  double bound = std::nan(""), gap = std::nan(""), seconds = 0.0;
  double hover_deflection = std::nan("");  ///< recomputed ‖K⁺c‖ (m), with --max-hover-deflection
  nlohmann::json extra = nlohmann::json::object();
  // The search's options from the command line (the MIP's warm start changes hover and limit).
  auto search_options = [&](const optimize::Constraints& constraints, double time_limit) {
    optimize::SearchOptions sopt;
    sopt.modules = o.modules;
    sopt.objective = objective;
    sopt.constraints = constraints;
    sopt.score = so;
    sopt.threads = o.threads;
    sopt.seed = o.seed;
    sopt.iterations = o.iterations;
    sopt.time_limit = time_limit;
    sopt.constraints.max_hover_deflection_m = o.max_hover_deflection;
    if (std::string w = sopt.validate(); !w.empty()) throw InputError(w);
    return sopt;
  };
  if (o.method == "search") {
    const optimize::SearchOptions sopt = search_options(k, o.time_limit);
    const optimize::SearchResult r = optimize::search(sopt, params, progress);
    status = r.status;
    message = r.message;
    best = r.best;
    sc = r.score;
    seconds = r.seconds;
    if (sc.feasible && optimize::is_maximised(objective) && std::isfinite(sc.upper)) extra["value_upper_bound"] = sc.upper;
    extra["evaluations"] = r.evaluations;
    extra["time_to_best_s"] = r.time_to_best;
    if (o.max_hover_deflection > 0.0 && !best.empty()) {
      // Recomputed at the hover input the search scored with (min-norm, or uniform).
      hover_deflection = optimize::hover_deflection(best, params, k.hover);
      extra["hover_deflection_m"] = num(hover_deflection);
      extra["max_hover_deflection_m"] = o.max_hover_deflection;
    }
    if (status == SolveStatus::kInfeasible) {
      throw InfeasibleError("optimize: " + r.message +
                            " (the heuristic search cannot prove infeasibility; try --method mip)");
    }
  } else {
    optimize::MipOptions mo;
    mo.modules = o.modules;
    mo.objective = objective;
    mo.constraints = k;
    mo.score = so;
    mo.time_limit = o.time_limit;
    mo.threads = o.threads;
    mo.graph_radius = o.graph_radius;
    mo.max_hover_deflection = o.max_hover_deflection;
    if (std::string w = mo.validate(); !w.empty()) throw InputError(w);
    if (!std::isfinite(o.warm_start) || (o.warm_start < 0.0 && o.warm_start != -1.0))
      throw InputError("--warm-start: must be >= 0 seconds (0: off), got " + plain(o.warm_start));
    const double warm = o.warm_start < 0.0 ? kWarmStartShare * o.time_limit : o.warm_start;
    if (warm >= o.time_limit)
      throw InputError("--warm-start: " + plain(warm) + " s leaves no time for the MIP within --time-limit " +
                       plain(o.time_limit) + " s");
    nlohmann::json ws = {{"seconds", warm}};
    double search_seconds = 0.0;
    if (warm > 0.0) {
      // The search with the MIP's restrictions (uniform hover input, same constraints and rotor
      // options) for the first share of the time; its best is the MIP's incumbent at the start.
      optimize::Constraints uniform = k;
      uniform.hover = optimize::HoverMode::kUniform;
      const optimize::SearchResult sr = optimize::search(search_options(uniform, warm), params, progress);
      search_seconds = sr.seconds;
      ws["search_status"] = to_string(sr.status);
      ws["search_value"] = num(sr.best.empty() ? std::nan("") : sr.score.value);
      if (!sr.best.empty()) mo.start = sr.best;
    }
    if (warm > 0.0 && !mo.start) {
      // The search found no configuration with a uniform hover input: sample C3v-symmetric ones
      // (uniform hover by construction) for the rest of the warm-start share.
      std::string note;
      const double left = std::max(warm - search_seconds, kMinSymmetricSeconds);
      mo.start = optimize::symmetric_start(mo, params, left, o.seed, &note);
      search_seconds += left;
      ws["fallback"] = note;
      if (!o.quiet) std::cerr << "[optimize mip] " << note << "\n";
    }
    mo.time_limit = o.time_limit - std::max(search_seconds, 0.0);
    if (!(mo.time_limit > 0.0)) mo.time_limit = o.time_limit * (1.0 - kWarmStartShare);
    optimize::MipResult r = optimize::solve_mip(mo, params, progress);
    r.seconds += search_seconds;
    ws["used"] = r.start_used;
    ws["message"] = r.start_message.empty() ? std::string(warm > 0.0 ? "search found nothing" : "off") : r.start_message;
    if (r.start_used) ws["model_value"] = num(r.start_model_value);
    extra["warm_start"] = ws;
    if (!o.quiet && warm > 0.0) std::cerr << "[optimize mip] warm start: " << ws["message"].get<std::string>() << "\n";
    status = r.status;
    message = r.message;
    best = r.best;
    sc = r.score;
    seconds = r.seconds;
    if (r.found && r.has_bound) {
      bound = r.bound;
      gap = r.gap;
    }
    extra["nodes"] = r.nodes;
    extra["sites"] = r.sites;
    extra["rows"] = r.rows;
    extra["columns"] = r.columns;
    extra["cone_cuts"] = r.cuts_added;
    extra["model_value"] = num(r.model_value);
    extra["hover_input"] = "uniform";
    if (r.has_hover_deflection) {
      // ‖K⁺c‖₂ of eqs. (43)–(44) recomputed by the structure library on the result's own frame.
      extra["hover_deflection_m"] = num(r.hover_deflection);
      extra["model_hover_deflection_m"] = num(r.model_hover_deflection);
      extra["max_hover_deflection_m"] = o.max_hover_deflection;
      hover_deflection = r.hover_deflection;
    }
    if (status == SolveStatus::kInfeasible) throw InfeasibleError("optimize --method mip: " + r.message);
  }
  if (best.empty()) throw SolverError("optimize: " + message);
  if (!o.quiet) {
    std::cerr << "[optimize] done: " << to_string(status) << ", value " << fmt(sc.value, 6);
    if (std::isfinite(bound)) std::cerr << ", bound " << fmt(bound, 6) << ", gap " << fmt(100.0 * gap, 3) << "%";
    std::cerr << ", " << fmt(seconds, 2) << " s\n";
  }
  // Re-check outside the model.
  optimize::Constraints kv = k;
  if (o.method == "mip") kv.hover = optimize::HoverMode::kUniform;
  const optimize::Verification v = optimize::verify(best, params, objective, kv, so);
  const Configuration c = Configuration::create("optimized-" + std::to_string(o.modules) + "-" + o.objective, best, params);
  const bool agrees = v.valid && v.dof == o.dof && std::abs(v.value - sc.value) <= kRecheckRelative * std::max(1.0, std::abs(sc.value));
  if (!o.output.empty()) save_config_file(c, o.output);
  nlohmann::json j = {
      {"objective", o.objective},
      {"method", o.method},
      {"value", num(sc.value)},
      {"status", to_string(status)},
      {"bound", num(bound)},
      {"gap", num(gap)},
      {"seconds", seconds},
      {"modules", o.modules},
      {"dof", o.dof},
      {"message", message},
      {"config", config_to_json(c)},
      {"recheck", {{"valid", v.valid}, {"dof", v.dof}, {"wake_violations", v.wake_violations},
                   {"value", num(v.value)}, {"agrees", agrees}, {"program_status", to_string(v.program_status)}}},
  };
  j.update(extra);
  if (!o.output.empty()) j["output"] = o.output;
  if (o.json) {
    print_json(j);
  } else {
    std::cout << "optimize " << o.modules << " modules, " << o.dof << "DOF, objective " << o.objective << " ("
              << o.method << "): " << to_string(status) << "\n";
    Table t({"value", "bound", "gap", "seconds", "recheck value", "agrees"});
    t.add_row({fmt(sc.value, 6), std::isfinite(bound) ? fmt(bound, 6) : "-",
               std::isfinite(gap) ? fmt(100.0 * gap, 3) + "%" : "-", fmt(seconds, 2), fmt(v.value, 6),
               agrees ? "yes" : "NO"});
    std::cout << t.str() << "\n";
    if (o.max_hover_deflection > 0.0)
      std::cout << "hover deflection ||K+ c||_2 (structure library): "
                << (std::isfinite(hover_deflection) ? plain(hover_deflection) + " m" : std::string("-"))
                << " (limit " << plain(o.max_hover_deflection) << " m)\n\n";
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
    if (!o.output.empty()) std::cout << "wrote " << o.output << "\n";
  }
  *code = (status == SolveStatus::kLimit || status == SolveStatus::kFeasible || status == SolveStatus::kOptimal)
              ? ExitCode::kOk
              : exit_code_for(status);
}

void setup(CLI::App& app, ExitCode* code) {
  auto o = std::make_shared<OptimizeCli>();
  auto* cmd = app.add_subcommand(
      "optimize",
      "Optimise a configuration of N modules (Section V). --method search: multi-threaded simulated annealing over "
      "valid configurations (seeded, reproducible), every candidate scored exactly; --method mip: the mixed-integer "
      "model of Program V.1 solved with Cbc (tangent cuts for the cones, one branch and bound; torque objective, "
      "uniform hover input, sites within --graph-radius hops of a root module). Objectives: torque (Program V.1: "
      "largest torque ball around hover, Program III.3, N m), thrust (N), ellipse (Q_s, --s), sigma1 and sigma2 "
      "(structure, minimised), power (hover power sum (u^h)^1.5, minimised). The result is re-checked outside the "
      "model. Exit 3 if infeasible, 4 if the time limit ends with nothing found.");
  cmd->add_option("--modules", o->modules, "number of modules N (1..100, default 12)");
  cmd->add_option("--dof", o->dof, "required DOF = rank M_tt: 4, 5 or 6 (default 6)");
  cmd->add_option("--objective", o->objective, "torque | thrust | ellipse | sigma1 | sigma2 | power (default torque)");
  cmd->add_option("--method", o->method, "search (default) | mip");
  cmd->add_option("--time-limit", o->time_limit, "wall-clock limit in seconds (default 60)");
  cmd->add_option("--threads", o->threads, "worker threads of the search, also the MIP's warm start (default 2; the result depends on seed, threads and iterations, not on the machine); Cbc itself runs on one thread");
  cmd->add_option("--seed", o->seed, "random seed of the search (default 1)");
  cmd->add_option("--iterations", o->iterations, "annealing iterations per thread (default 200000: about 5-10 s for n = 12 on one core)");
  cmd->add_option("--min-authority", o->min_authority,
                  "AXIS=VALUE lower bound on the Moore-Penrose authority (thrust_3d, torque_3d, fx..tz; N, N m); "
                  "repeatable");
  cmd->add_option("--layers", o->layers, "at most L layers (default: no limit)");
  cmd->add_flag("--no-wake", o->no_wake, "allow modules in the wake of others (eq. 38 off)");
  cmd->add_option("--hover-input", o->hover, "min-norm (u^h = M_tt+ t^h, default) | uniform (u^h = u 1)");
  cmd->add_option("--s", o->s, "s of the ellipse objective Q_s (default 1)");
  cmd->add_option("--graph-radius", o->graph_radius, "MIP sites: G_k with k = this, plus the warm start's sites (default 1; the LP of G_2 for "
                  "n = 12 takes longer than a 60 s limit allows)");
  cmd->add_option("--warm-start", o->warm_start,
                  "MIP: seconds of the search (uniform hover input, same constraints) run first; its best is "
                  "Cbc's first incumbent; counted in --time-limit (default 25% of it, 0: off)");
  cmd->add_option("--max-hover-deflection", o->max_hover_deflection,
                  "structural constraint of eqs. (40)-(44), ||K+ c||_2 <= M metres (all 6 DOF of every joint) with K the "
                  "frame stiffness and c the hover load (module thrust, drag torque and weight on the 20 vertex joints) "
                  "at the uniform hover input (mip) or the programs' hover input (search: min-norm, or uniform with "
                  "--hover-input uniform); the result's deflection is recomputed by the structure library (default 0: off)");
  cmd->add_option("-o,--output", o->output, "write the best configuration (configuration file format)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_flag("--quiet", o->quiet, "no progress lines on stderr");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("optimize", setup);

}  // namespace
}  // namespace dodeca::cli
