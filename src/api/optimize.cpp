#include "dodeca/api/optimize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dodeca/api/json.hpp"
#include "dodeca/api/limits.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/optimize/certify.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The request's constraints, validated. @throws InputError / InfeasibleError.
optimize::Constraints constraints_of(const OptimizeRequest& q) {
  optimize::Constraints k;
  k.dof = q.dof;
  k.max_layers = q.layers;
  k.wake = q.wake;
  k.min_authority = q.min_authority;
  check(limits::kDof, q.dof);
  check(limits::kModules, q.modules);
  check(limits::kTimeLimit, q.time_limit);
  check(limits::kThreads, q.threads);
  check(limits::kIterations, q.iterations);
  check(limits::kLayers, q.layers);
  check(limits::kOptimizeS, q.s);
  check(limits::kGraphRadius, q.graph_radius);
  check(limits::kWarmStart, q.warm_start);
  check(limits::kMaxHoverDeflection, q.max_hover_deflection);
  for (const auto& m : q.min_authority) check(limits::kMinAuthority, m.value);
  if (q.hover == "uniform") {
    k.hover = optimize::HoverMode::kUniform;
  } else if (q.hover != "min-norm") {
    throw InputError("--hover-input: expected min-norm or uniform, got '" + q.hover + "'");
  }
  if (std::string w = k.validate(); !w.empty()) throw InputError(w);
  (void)optimize::objective_from_string(q.objective);
  if (q.method != "search" && q.method != "mip" && q.method != "certify")
    throw InputError("--method: expected search, mip or certify, got '" + q.method + "'");
  if ((!q.checkpoint.empty() || !q.resume.empty()) && q.method != "certify")
    throw InputError(std::string(q.checkpoint.empty() ? "--resume" : "--checkpoint") +
                     ": only for --method certify, not " + q.method);
  check(limits::kCheckpointInterval, q.checkpoint_interval);
  if ((q.exchange && q.method == "mip") || (q.certify_peers && q.method != "certify"))
    throw InputError("--method " + q.method +
                     ": runs in one process; the multi-process (island) search is --method search, the shared "
                     "branch and bound --method certify");
  check(limits::kRounds, q.rounds);
  check(limits::kNodeLimit, q.node_limit);
  check(limits::kStartSamples, q.start_samples);
  check(limits::kRootCutPasses, q.root_cut_passes);
  if (q.start && static_cast<int>(q.start->size()) != q.modules)
    throw InputError("start: has " + std::to_string(q.start->size()) + " modules, --modules is " +
                     std::to_string(q.modules));
  if (std::string why = optimize::infeasibility_reason(q.modules, k, q.params); !why.empty())
    throw InfeasibleError("optimize: infeasible request: " + why);
  return k;
}

optimize::ScoreOptions score_options(const OptimizeRequest& q) {
  optimize::ScoreOptions so;
  so.ellipse_s = q.s;
  return so;
}

/// The search's options from the request (the MIP's warm start changes hover and limit).
optimize::SearchOptions search_options(const OptimizeRequest& q, const optimize::Constraints& k, double time_limit) {
  optimize::SearchOptions s;
  s.modules = q.modules;
  s.objective = optimize::objective_from_string(q.objective);
  s.constraints = k;
  s.constraints.max_hover_deflection_m = q.max_hover_deflection;
  s.score = score_options(q);
  s.threads = q.threads;
  s.seed = q.seed + static_cast<unsigned long long>(q.island);
  s.exchange = q.exchange;
  s.iterations = q.iterations;
  s.rounds = q.rounds;
  s.time_limit = time_limit;
  s.start = q.start;
  s.cancel = q.cancel;
  if (std::string w = s.validate(); !w.empty()) throw InputError(w);
  return s;
}

/// The warm start's seconds (--warm-start, or kWarmStartShare of the limit), leaving time for
/// `what` (the MIP, the branch and bound). @throws InputError naming --warm-start.
double warm_start_budget(const OptimizeRequest& q, const std::string& what) {
  if (!std::isfinite(q.warm_start) || (q.warm_start < 0.0 && q.warm_start != -1.0))
    throw InputError("--warm-start: must be >= 0 seconds (0: off), got " + plain(q.warm_start));
  const double warm = q.warm_start < 0.0 ? kWarmStartShare * q.time_limit : q.warm_start;
  if (warm >= q.time_limit)
    throw InputError("--warm-start: " + plain(warm) + " s leaves no time for " + what + " within --time-limit " +
                     plain(q.time_limit) + " s");
  return warm;
}

/// With --max-hover-deflection: the best configuration's hover deflection recomputed by the
/// structure library at the hover input the method scored with (min-norm, or uniform).
void report_hover_deflection(const OptimizeRequest& q, const optimize::Constraints& k, OptimizeReport& out) {
  if (!(q.max_hover_deflection > 0.0) || out.best.empty()) return;
  out.hover_deflection = optimize::hover_deflection(out.best, q.params, k.hover);
  out.extra["hover_deflection_m"] = num(out.hover_deflection);
  out.extra["max_hover_deflection_m"] = q.max_hover_deflection;
}

void run_search(const OptimizeRequest& q, const optimize::Constraints& k, const optimize::ProgressCallback& progress,
                OptimizeReport& out) {
  const optimize::SearchResult r = optimize::search(search_options(q, k, q.time_limit), q.params, progress);
  out.status = r.status;
  out.message = r.message;
  out.best = r.best;
  out.score = r.score;
  out.seconds = r.seconds;
  if (r.score.feasible && optimize::is_maximised(optimize::objective_from_string(q.objective)) &&
      std::isfinite(r.score.upper))
    out.extra["value_upper_bound"] = r.score.upper;
  out.extra["evaluations"] = r.evaluations;
  out.extra["time_to_best_s"] = r.time_to_best;
  out.extra["rounds"] = r.rounds;
  report_hover_deflection(q, k, out);
  if (r.status == SolveStatus::kInfeasible)
    throw InfeasibleError("optimize: " + r.message + " (the heuristic search cannot prove infeasibility; try --method mip)");
}

/// The MIP's warm start: the search under the MIP's restrictions (uniform hover input) for the
/// first share of the time, then the C3v-symmetric sampler if it found nothing. Returns the
/// seconds spent and sets mo.start.
double warm_start(const OptimizeRequest& q, const optimize::Constraints& k, double warm,
                  const optimize::ProgressCallback& progress, optimize::MipOptions& mo, nlohmann::json& ws) {
  double spent = 0.0;
  if (q.start) {
    mo.start = q.start;
    ws["given"] = true;
  } else {
    optimize::Constraints uniform = k;
    uniform.hover = optimize::HoverMode::kUniform;
    const optimize::SearchResult sr = optimize::search(search_options(q, uniform, warm), q.params, progress);
    spent = sr.seconds;
    ws["search_status"] = to_string(sr.status);
    ws["search_value"] = num(sr.best.empty() ? kNaN : sr.score.value);
    if (!sr.best.empty()) mo.start = sr.best;
  }
  if (!mo.start && !q.cancel.requested()) {
    // No configuration with a uniform hover input: sample C3v-symmetric ones (uniform hover by
    // construction) for the rest of the warm-start share.
    std::string note;
    const double left = std::max(warm - spent, kMinSymmetricSeconds);
    const auto t0 = std::chrono::steady_clock::now();
    mo.start = optimize::symmetric_start(mo, q.params, left, q.seed, &note);
    spent += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();  // may stop at its sample limit
    ws["fallback"] = note;
  }
  return spent;
}

void run_mip(const OptimizeRequest& q, const optimize::Constraints& k, const optimize::ProgressCallback& progress,
             OptimizeReport& out) {
  optimize::MipOptions mo;
  mo.modules = q.modules;
  mo.objective = optimize::objective_from_string(q.objective);
  mo.constraints = k;
  mo.score = score_options(q);
  mo.time_limit = q.time_limit;
  mo.threads = q.threads;
  mo.graph_radius = q.graph_radius;
  mo.node_limit = q.node_limit;
  mo.symmetric_samples = q.start_samples;
  mo.root_cut_passes = q.root_cut_passes;
  mo.max_hover_deflection = q.max_hover_deflection;
  mo.cancel = q.cancel;
  if (std::string w = mo.validate(); !w.empty()) throw InputError(w);
  const double warm = warm_start_budget(q, "the MIP");
  nlohmann::json ws = {{"seconds", warm}};
  const double spent = warm > 0.0 || q.start ? warm_start(q, k, warm, progress, mo, ws) : 0.0;
  mo.time_limit = q.time_limit - std::max(spent, 0.0);
  if (!(mo.time_limit > 0.0)) mo.time_limit = q.time_limit * (1.0 - kWarmStartShare);
  optimize::MipResult r = optimize::solve_mip(mo, q.params, progress);
  r.seconds += spent;
  ws["seconds_spent"] = spent;  // "seconds" is the budget: a search may end its iterations sooner
  ws["used"] = r.start_used;
  ws["message"] = r.start_message.empty() ? std::string(warm > 0.0 ? "search found nothing" : "off") : r.start_message;
  if (r.start_used) ws["model_value"] = num(r.start_model_value);
  out.extra["warm_start"] = ws;
  out.status = r.status;
  out.message = r.message;
  // Nothing found although a start was offered: say why the start was not taken.
  if (!r.found && !r.start_used && !r.start_message.empty()) out.message += " (" + r.start_message + ")";
  out.best = r.best;
  out.score = r.score;
  out.seconds = r.seconds;
  if (r.found && r.has_bound) {
    out.bound = r.bound;
    out.gap = r.gap;
  }
  out.extra["nodes"] = r.nodes;
  out.extra["sites"] = r.sites;
  out.extra["rows"] = r.rows;
  out.extra["columns"] = r.columns;
  out.extra["cone_cuts"] = r.cuts_added;
  out.extra["root_cut_passes"] = r.root_cut_passes;
  out.extra["model_value"] = num(r.model_value);
  out.extra["hover_input"] = "uniform";
  if (r.has_hover_deflection) {
    // ‖K⁺c‖₂ of eqs. (43)–(44) recomputed by the structure library on the result's own frame.
    out.hover_deflection = r.hover_deflection;
    out.extra["hover_deflection_m"] = num(r.hover_deflection);
    out.extra["model_hover_deflection_m"] = num(r.model_hover_deflection);
    out.extra["max_hover_deflection_m"] = q.max_hover_deflection;
  }
  if (r.status == SolveStatus::kInfeasible) throw InfeasibleError("optimize --method mip: " + r.message);
}

/// The certified branch and bound (certify.hpp), its first incumbent from the search under the
/// same constraints and hover convention (or the given start).
void run_certify(const OptimizeRequest& q, const optimize::Constraints& k, const optimize::ProgressCallback& progress,
                 OptimizeReport& out) {
  optimize::CertifyOptions co;
  co.modules = q.modules;
  co.objective = optimize::objective_from_string(q.objective);
  co.constraints = k;
  co.constraints.max_hover_deflection_m = q.max_hover_deflection;
  co.score = score_options(q);
  co.threads = q.threads;
  co.cancel = q.cancel;
  co.checkpoint = q.checkpoint;
  co.checkpoint_interval = q.checkpoint_interval;
  co.peers = q.certify_peers;
  const bool ranks = q.certify_peers && q.certify_peers->size() > 1;
  // One file per run: the ranks' states are not merged into one (each holds its share only).
  if (ranks && (!q.checkpoint.empty() || !q.resume.empty()))
    throw InputError(std::string(q.checkpoint.empty() ? "--resume" : "--checkpoint") +
                     ": not supported over more than one rank");
  if (!q.resume.empty()) co.resume = optimize::load_checkpoint(q.resume);
  if (std::string w = co.validate(); !w.empty()) throw InputError("--method certify: " + w);
  // A resumed run has the checkpoint's incumbent: no search first unless asked for.
  const bool resumed_best = co.resume && !co.resume->best.empty();
  // Above the enumerated sizes the branch and bound only bounds: the search takes the whole limit.
  const bool enumerated = q.modules <= optimize::kCertifyEnumeratedModules;
  const double warm = resumed_best && q.warm_start < 0.0    ? 0.0
                      : !enumerated && q.warm_start < 0.0 ? q.time_limit
                                                          : warm_start_budget(q, "the branch and bound");
  nlohmann::json ws = {{"seconds", warm}};
  double spent = 0.0, start_found_at = 0.0;
  if (q.start) {
    co.start = q.start;
    ws["given"] = true;
  } else if (warm > 0.0) {
    const optimize::SearchResult sr = optimize::search(search_options(q, k, warm), q.params, progress);
    spent = sr.seconds;
    start_found_at = sr.time_to_best;
    ws["search_status"] = to_string(sr.status);
    ws["search_value"] = num(sr.best.empty() ? kNaN : sr.score.value);
    if (!sr.best.empty()) co.start = sr.best;
  }
  co.time_limit = std::max(q.time_limit - spent, 0.0);
  if (!(co.time_limit > 0.0)) co.time_limit = q.time_limit * (1.0 - kWarmStartShare);
  const optimize::CertifyResult r = optimize::certify(co, q.params, progress);
  ws["seconds_spent"] = spent;
  ws["used"] = r.start_used;
  ws["message"] = r.start_used ? std::string("the start was the first incumbent")
                               : std::string(co.start ? "the start is infeasible" : (warm > 0.0 ? "search found nothing" : "off"));
  out.extra["warm_start"] = ws;
  if (!q.checkpoint.empty()) out.extra["checkpoint"] = q.checkpoint;
  if (co.resume) {
    out.extra["resumed_animals"] = r.animals_resumed;
    out.extra["seconds_before"] = r.seconds_before;
  }
  out.status = r.status;
  out.message = r.message;
  out.best = r.best;
  out.score = r.score;
  out.seconds = r.seconds + spent;
  if (r.found) {
    out.bound = r.bound;
    out.gap = r.gap;
  }
  out.extra["nodes"] = r.nodes;
  out.extra["leaves"] = r.leaves;
  out.extra["quick_leaves"] = r.quick_leaves;
  out.extra["animals"] = r.animals;
  out.extra["animals_pruned"] = r.animals_pruned;
  out.extra["rotation_reduced"] = r.rotation_reduced;
  out.extra["lp_solves"] = r.lp_solves;
  out.extra["allocation_rows"] = r.allocation_rows;
  out.extra["allocation_row_cuts"] = r.allocation_row_cuts;
  out.extra["bound_over_all_animals"] = r.bound_over_all_animals;
  out.extra["first_pass_s"] = r.first_pass_seconds;
  if (co.peers) {  // dodeca-mpi: the counters above are the sums over the ranks
    out.extra["nodes_all_ranks"] = r.nodes;
    out.extra["nodes_per_rank"] = r.nodes_per_rank;
    out.extra["animals_explored_per_rank"] = r.animals_explored_per_rank;
  }
  nlohmann::json history = nlohmann::json::array();
  for (const auto& h : r.bound_history)
    history.push_back({{"seconds", h.seconds + spent},
                       {"incumbent", h.has_incumbent ? num(h.incumbent) : nlohmann::json(nullptr)},
                       {"bound", h.has_bound ? num(h.bound) : nlohmann::json(nullptr)},
                       {"fraction_done", h.fraction_done}});
  out.extra["bound_history"] = history;
  // The best is the start when no candidate of the branch and bound beat it.
  const bool best_is_start = r.start_used && r.found && r.best == *co.start;
  out.extra["time_to_best_s"] = best_is_start ? start_found_at : r.time_to_best + spent;
  out.extra["hover_input"] = q.hover;
  report_hover_deflection(q, k, out);
  if (r.status == SolveStatus::kInfeasible) throw InfeasibleError("optimize --method certify: " + r.message + " (proven)");
}

}  // namespace

optimize::MinAuthority parse_min_authority(const std::string& kv) { return parse_authority_bound(kv, "--min-authority"); }

const Schema<OptimizeRequest>& optimize_schema() {
  using R = OptimizeRequest;
  auto given = [](const std::vector<std::string>& names, const char* name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  static const Schema<R> kSchema{
      "optimize",
      {
          {{"modules", "", "number of modules N", limits::kModules, {}, {}, ""}, &R::modules},
          {{"dof", "", "required DOF = rank of M_tt", limits::kDof, {}, {}, ""}, &R::dof},
          {{"objective", "",
            "torque (Program V.1, N m), thrust (N), ellipse (Q_s with s), sigma1 and sigma2 (structure, minimised), power "
            "(hover power sum (u^h)^1.5, minimised)",
            {}, {"torque", "thrust", "ellipse", "sigma1", "sigma2", "power"}, {}, ""},
           &R::objective},
          {{"method", "",
            "search (simulated annealing, every candidate scored exactly), mip (Program V.1 with Cbc) or certify (branch "
            "and bound over every animal and rotor/spin choice: proves the optimum)",
            {}, {"search", "mip", "certify"}, {}, ""},
           &R::method},
          {{"time_limit", "s", "wall-clock limit of the whole run, warm start included", limits::kTimeLimit, {}, {}, ""},
           &R::time_limit},
          {{"threads", "", "worker threads of the search and the warm start, certify's explorers (Cbc runs on one)",
            limits::kThreads, {}, {}, ""},
           &R::threads},
          {{"seed", "", "random seed of the search (the result depends on seed, threads and iterations, not the machine)",
            {}, {}, {}, ""},
           &R::seed},
          {{"iterations", "", "annealing iterations per thread and round; given, the run is reproducible",
            limits::kIterations, {}, {}, ""},
           &R::iterations},
          {{"rounds", "", "search rounds of iterations per thread, each restarting the chains (0: until time_limit)",
            limits::kRounds, {}, {}, "0, or 1 when iterations is given"},
           &R::rounds},
          {{"min_authority", "N or N m",
            "lower bounds on the Moore-Penrose authority, AXIS=VALUE with axis thrust_3d, torque_3d, fx ... tz (repeatable)",
            limits::kMinAuthority, {}, {}, "none"},
           &R::min_authority},
          {{"layers", "", "at most this many layers (0: no limit)", limits::kLayers, {}, {}, ""}, &R::layers},
          {{"wake", "", "wake exclusion (eq. 38): no module in the wake of another", {}, {}, {}, ""}, &R::wake},
          {{"hover", "", "the hover input of the programs: min-norm (u^h = M_tt+ t^h) or uniform (u^h = u 1)", {},
            {"min-norm", "uniform"}, {"hover_input"}, ""},
           &R::hover},
          {{"s", "", "s of the ellipse objective Q_s", limits::kOptimizeS, {}, {}, ""}, &R::s},
          {{"graph_radius", "", "MIP: candidate sites within this many hops of a root module, plus the warm start's",
            limits::kGraphRadius, {}, {}, ""},
           &R::graph_radius},
          {{"node_limit", "", "MIP: Cbc stops after this many branch-and-bound nodes (0: none)", limits::kNodeLimit, {},
            {}, ""},
           &R::node_limit},
          {{"start_samples", "", "MIP: the symmetric fallback start stops after this many samples (0: its time share only)",
            limits::kStartSamples, {}, {}, ""},
           &R::start_samples},
          {{"root_cut_passes", "", "MIP: passes of cone tangent cuts refining the root LP before Cbc (0: off)",
            limits::kRootCutPasses, {}, {}, ""},
           &R::root_cut_passes},
          {{"warm_start", "s",
            "MIP, certify: seconds of search first, its best the first incumbent; counted in time_limit (0: off)",
            limits::kWarmStart, {}, {}, "25% of time_limit; all of it for certify above 8 modules"},
           &R::warm_start},
          {{"max_hover_deflection", "m",
            "eqs. (40)-(44): the frame deflection under the hover load, norm of K^+ c, at most this; recomputed by the "
            "structure library (0: off)",
            limits::kMaxHoverDeflection, {}, {}, ""},
           &R::max_hover_deflection},
          {{"checkpoint", "", "certify: save the state to this file (write-then-rename) as the run goes and when it ends",
            {}, {}, {}, "none"},
           &R::checkpoint},
          {{"checkpoint_interval", "s", "certify: seconds between two checkpoints", limits::kCheckpointInterval, {}, {},
            ""},
           &R::checkpoint_interval},
          {{"resume", "", "certify: continue the certification a checkpoint saved (the same options)", {}, {}, {},
            "none"},
           &R::resume},
      },
      [given](R& r, const std::vector<std::string>& names) {
        r.rounds = rounds_or_default(given(names, "rounds") ? std::optional<int>(r.rounds) : std::nullopt,
                                     given(names, "iterations"));
        for (const char* f : {"checkpoint", "checkpoint_interval", "resume"})
          if (given(names, f) && r.method != "certify")
            throw InputError(cli_flag(f) + ": only for --method certify, not " + r.method);
      }};
  return kSchema;
}

OptimizeReport optimize(const OptimizeRequest& q, const optimize::ProgressCallback& progress) {
  const optimize::Constraints k = constraints_of(q);
  OptimizeReport out;
  out.request = q;
  out.bound = out.gap = out.hover_deflection = kNaN;
  if (q.method == "search")
    run_search(q, k, progress, out);
  else if (q.method == "certify")
    run_certify(q, k, progress, out);
  else
    run_mip(q, k, progress, out);
  if (out.best.empty()) {
    if (out.status == SolveStatus::kInterrupted) return out;
    throw SolverError("optimize: " + out.message, out.status);
  }
  // Re-check outside the model, under the hover convention the method optimised with.
  const optimize::Objective objective = optimize::objective_from_string(q.objective);
  optimize::Constraints kv = k;
  if (q.method == "mip") kv.hover = optimize::HoverMode::kUniform;
  const optimize::ScoreOptions so = score_options(q);
  out.recheck.verification = optimize::verify(out.best, q.params, objective, kv, so);
  const auto& v = out.recheck.verification;
  out.recheck.agrees = v.valid && v.dof == q.dof &&
                       std::abs(v.value - out.score.value) <= kRecheckRelative * std::max(1.0, std::abs(out.score.value));
  out.config = Configuration::create("optimized-" + std::to_string(q.modules) + "-" + q.objective, out.best, q.params);
  return out;
}

nlohmann::json progress_json(const optimize::Progress& p) {
  nlohmann::json j = {{"phase", p.phase},
                      {"seconds", p.seconds},
                      {"incumbent", p.has_incumbent ? num(p.incumbent) : nlohmann::json(nullptr)},
                      {"bound", p.has_bound ? num(p.bound) : nlohmann::json(nullptr)},
                      {"gap", p.has_incumbent && p.has_bound ? num(p.gap) : nlohmann::json(nullptr)}};
  j[p.phase == "mip" || p.phase == "certify" ? "nodes" : "evaluations"] = p.nodes;
  if (p.fraction_done >= 0.0) j["fraction_done"] = p.fraction_done;
  if (p.first_pass_done >= 0.0) j["first_pass_done"] = p.first_pass_done;
  return j;
}

nlohmann::json to_json(const OptimizeReport& r) {
  const auto& v = r.recheck.verification;
  nlohmann::json j = {
      {"objective", r.request.objective},
      {"method", r.request.method},
      {"value", r.best.empty() ? nlohmann::json(nullptr) : num(r.score.value)},
      {"status", to_string(r.status)},
      {"bound", num(r.bound)},
      {"gap", num(r.gap)},
      {"seconds", r.seconds},
      {"modules", r.request.modules},
      {"dof", r.request.dof},
      {"message", r.message},
      {"config", r.config ? config_to_json(*r.config) : nlohmann::json(nullptr)},
      {"recheck", {{"valid", v.valid}, {"dof", v.dof}, {"wake_violations", v.wake_violations},
                   {"value", num(v.value)}, {"agrees", r.recheck.agrees},
                   {"program_status", to_string(v.program_status)}}},
  };
  j.update(r.extra);
  return j;
}

}  // namespace dodeca::api
