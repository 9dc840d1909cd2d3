// One branch and bound over the outer approximation (Section V.F), and what its result means.
#include "cbc_run.hpp"

// CbcModel.hpp first: CbcCutGenerator.hpp uses CbcNode without declaring it.
#include <CbcModel.hpp>
#include <CbcCutGenerator.hpp>
#include <CbcEventHandler.hpp>
#include <CoinTime.hpp>
#include <OsiAuxInfo.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "root_cuts.hpp"
#include "structural.hpp"

namespace dodeca::optimize::mip {

namespace {

/// Seconds between progress reports from the event handler.
constexpr double kProgressPeriod = 1.0;
/// Cut passes at the root and at other nodes (tangent cuts converge geometrically).
constexpr int kRootCutPasses = 50;
constexpr int kNodeCutPasses = 5;
/// After the root cut loop Cbc keeps this many of its slowest passes in reserve for the LPs it
/// solves after its deadline (a node LP cut by Clp's limit, then its final LP): with one pass,
/// 19.7 s past a 600 s limit at n = 12.
constexpr double kPassReserve = 4.0;
/// Least time (seconds) left for Cbc's branch and bound to be started at all.
constexpr double kMinBranchAndBoundSeconds = 0.5;
/// Cbc is started only if its budget exceeds this many root-LP times (it cannot stop inside an LP).
constexpr double kRootLpRepeats = 1.0;
/// CbcModel special option bit 2 (4): do not re-solve an integral solution with the integers
/// fixed (that LP lacks the node's local cone cuts).
constexpr int kKeepNodeSolution = 4;
/// Cbc's own stopping gaps (relative, absolute) on the outer approximation's objective r.
constexpr double kCbcRelativeGap = 1e-7;
constexpr double kCbcAbsoluteGap = 1e-9;
/// Relative agreement of the model value and the exact re-score for status `optimal` (on top of
/// the Lawson bracket `minimax_tolerance`).
constexpr double kOptimalAgreement = 1e-6;
/// Relative agreement of the model's ‖K⁺c‖ (J_V, k_D) and the structure library's (its own
/// frame) for status `optimal` with the structural constraint; both are sparse Cholesky solves
/// of the same frame (measured agreement ~1e-12).
constexpr double kDeflectionAgreement = 1e-6;

/// Cbc counts nodes in an int.
constexpr long long kMaxCbcNodes = 2000000000LL;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Keeps `m` as the incumbent of `out` when it scores feasible and better than the one there.
void offer_incumbent(const std::vector<ModuleSpec>& m, double model_value, const MipOptions& o,
                     const ModuleParams& params, MipResult& out) {
  const Score s = score(m, params, o.objective, o.constraints, o.score);
  if (s.feasible && (!out.found || s.merit > out.score.merit)) {
    out.found = true;
    out.best = m;
    out.score = s;
    out.model_value = model_value;
  }
}

/// Event handler: rejects incumbents that violate the cones, re-scores accepted ones exactly
/// outside the model, reports progress.
class Handler : public CbcEventHandler {
 public:
  Handler(const Model& m, const MipOptions& o, const ModuleParams& params, const ProgressCallback& progress,
          Clock::time_point t0, MipResult* out)
      : m_(m), o_(o), params_(params), progress_(progress), t0_(t0), out_(out) {}
  CbcAction event(CbcEvent e) override {
    const double t = seconds_since(t0_);
    if (t > stop_at || o_.cancel.requested()) {
      timed_out = true;
      return stop;  // Cbc checks maximumSeconds only between nodes; this also stops long cut loops
    }
    if (e == beforeSolution1 || e == beforeSolution2) return screen_candidate();
    if (e == solution || e == heuristicSolution) {
      if (const double* x = model_->bestSolution()) offer_incumbent(decode(m_.L, m_.d, x), x[m_.L.r], o_, params_, *out_);
    }
    if (progress_ && (t - last_ >= kProgressPeriod || e == solution)) report(t);
    return noAction;
  }
  CbcEventHandler* clone() const override { return new Handler(*this); }

  bool timed_out = false;
  double root_bound = kInf;  ///< the root LP's value (set before the branch and bound)
  double stop_at = kInf;     ///< seconds since t0 at which Cbc is stopped
  int rejected = 0;          ///< candidate incumbents killed for a cone violation
  int global_cuts = 0;       ///< tangent cuts added to the global pool at rejected candidates

 private:
  /// Cbc puts the candidate in bestSolution() for this event. A candidate outside a cone (e.g.
  /// from a heuristic) is rejected, and its tangent cuts go to the global cut pool so that no
  /// node accepts the same point again (outer approximation stays exact at incumbents).
  CbcAction screen_candidate() {
    const double* x = model_->bestSolution();
    if (!x) return noAction;
    if (cone_violation(m_.L, x, params_.u_min, params_.u_max) <= o_.cone_violation &&
        structural_violation(m_.L, x) <= o_.deflection_violation)
      return noAction;
    OsiCuts cs;
    ConeCuts at(m_.L, params_.u_min, params_.u_max, o_.cone_violation);
    at.generate_at(x, cs);
    for (int i = 0; i < cs.sizeRowCuts(); ++i) {
      model_->makeGlobalCut(cs.rowCutPtr(i));
      ++global_cuts;
    }
    ++rejected;
    return killSolution;
  }
  void report(double t) {
    last_ = t;
    Progress p;
    p.seconds = t;
    p.phase = "mip";
    p.has_incumbent = out_->found;
    p.incumbent = out_->score.value;
    // Cbc's best possible value is a bound once the root is processed; before, the root LP's.
    p.bound = model_->getNodeCount() > 0 ? -model_->getBestPossibleObjValue() : root_bound;
    p.has_bound = std::isfinite(p.bound) && std::abs(p.bound) < kInf;
    if (p.has_incumbent && p.has_bound && p.incumbent > 0.0) p.gap = std::max(0.0, (p.bound - p.incumbent) / p.incumbent);
    p.nodes = model_->getNodeCount();
    progress_(p);
  }
  const Model& m_;
  const MipOptions& o_;
  const ModuleParams& params_;
  const ProgressCallback& progress_;
  Clock::time_point t0_;
  MipResult* out_;
  double last_ = -1.0;
};

/// The root LP, solved before Cbc (which then starts from its optimal basis), with a wall-clock
/// limit. Its value is a valid bound even when Cbc stops inside the root cut loop (where Cbc's
/// own "best possible" is only the incumbent).
struct RootLp {
  bool solved = false;
  double bound = kInf;
  double seconds = 0.0;
};
RootLp solve_root_lp(OsiClpSolverInterface& solver, bool start_basis, double seconds_left) {
  RootLp root;
  const auto lp0 = Clock::now();
  solver.getModelPtr()->setMaximumWallSeconds(CoinWallclockTime() + std::max(0.0, seconds_left));
  if (start_basis) {
    solver.setHintParam(OsiDoDualInResolve, false, OsiHintDo);
    solver.resolve();
    solver.setHintParam(OsiDoDualInResolve, true, OsiHintTry);
  } else {
    solver.initialSolve();
  }
  root.seconds = seconds_since(lp0);
  if (solver.isProvenOptimal()) {
    root.solved = true;
    root.bound = -solver.getObjValue();
  }
  return root;
}

/// Cbc's settings: solver type 4 ("cuts are needed for an integral solution") with the cut
/// generator's mustCallAgain makes Cbc re-solve an integral node with the new cuts (a dummy
/// branch) instead of accepting it; limits and gaps.
void configure(CbcModel& model, OsiBabSolver& characteristics, ConeCuts& cuts, double seconds, bool structural,
               long long node_limit) {
  // Cbc checks its time limit between nodes only; a single LP of a large model can run for
  // minutes, so Clp gets the same wall-clock deadline (CoinWallclockTime is absolute).
  if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(model.solver())) {
    clp->getModelPtr()->setMaximumWallSeconds(CoinWallclockTime() + std::max(0.0, seconds));
    if (structural) clp->getModelPtr()->scaling(kStructuralScaling);
  }
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  model.solver()->messageHandler()->setLogLevel(0);
  characteristics.setSolverType(4);
  model.solver()->setAuxiliaryInfo(&characteristics);
  model.passInSolverCharacteristics(&characteristics);
  cuts.wall_deadline = CoinWallclockTime() + std::max(0.0, seconds);
  model.addCutGenerator(&cuts, 1, "cone tangents", true, true, true);
  model.cutGenerator(0)->setMustCallAgain(true);
  model.cutGenerator(0)->setWhetherCallAtEnd(true);
  model.cutGenerator(0)->setSwitchOffIfLessThan(0);
  // Bit 4: keep the node's LP solution as the incumbent (re-solving with the integers fixed
  // would drop the node's local cuts and return a point outside the cones).
  model.setSpecialOptions(model.specialOptions() | kKeepNodeSolution);
  model.setNumberStrong(0);
  model.setNumberBeforeTrust(0);
  model.setMaximumCutPassesAtRoot(kRootCutPasses);
  model.setMaximumCutPasses(kNodeCutPasses);
  model.setMaximumSeconds(std::max(0.0, seconds));
  if (node_limit > 0) model.setMaximumNodes(static_cast<int>(std::min<long long>(node_limit, kMaxCbcNodes)));
  model.setAllowableFractionGap(kCbcRelativeGap);
  model.setAllowableGap(kCbcAbsoluteGap);
}

/// A progress line of the root cut loop (before Cbc: no nodes yet).
void report_root_pass(const ProgressCallback& progress, double seconds, const MipResult& out, double bound) {
  if (!progress) return;
  Progress p;
  p.seconds = seconds;
  p.phase = "mip";
  p.has_incumbent = out.found;
  p.incumbent = out.score.value;
  p.bound = bound;
  p.has_bound = true;
  if (p.has_incumbent && p.incumbent > 0.0) p.gap = std::max(0.0, (bound - p.incumbent) / p.incumbent);
  progress(p);
}

}  // namespace

CbcOutcome run_cbc(const Model& m, OsiClpSolverInterface& solver, bool start_basis, const std::vector<double>& start_x,
                   const MipOptions& o, const ModuleParams& params, const ProgressCallback& progress,
                   Clock::time_point t0, MipResult& out) {
  const Layout& L = m.L;
  RootLp root = solve_root_lp(solver, start_basis, o.time_limit - seconds_since(t0));
  // Cbc's budget: the time left minus one LP time, which Cbc spends after it stops (its final
  // LP); measured 13 s over a 45 s budget at n = 12 without this reserve.
  double stop_at = std::max(seconds_since(t0), o.time_limit - root.seconds);
  auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(stop_at));
  ConeCuts cuts(L, params.u_min, params.u_max, o.cone_violation, o.fractional_cone_violation, deadline);
  if (!start_x.empty())
    offer_incumbent(decode(L, m.d, start_x.data()), start_x[static_cast<std::size_t>(L.r)], o, params, out);
  if (root.solved) {
    out.root_lp_bound = root.bound;
    // The outer approximation refined at the root before Cbc (root_cuts.hpp): Cbc's own cut
    // loop re-solves with a simplex that did not finish one pass at n = 12 in 600 s.
    const RootCutLoop loop = refine_root(
        solver, cuts, o.root_cut_passes, deadline, [&] { return o.cancel.requested(); },
        [&](double bound) { report_root_pass(progress, seconds_since(t0), out, bound); });
    root.bound = std::min(root.bound, loop.bound);
    out.root_cut_passes = loop.passes;
    if (loop.passes > 0) {
      // Cbc's LPs re-solve the refined LP: primal simplex, as the loop's passes. With Osi's
      // default (dual, then a primal clean-up) Cbc's first LP at n = 12 ran past the time
      // limit (75 s over a 200 s limit); with primal it branched (3 nodes in 20 s).
      solver.setHintParam(OsiDoDualInResolve, false, OsiHintDo);
      const double reserve = std::max(root.seconds, kPassReserve * loop.longest_pass_seconds);
      stop_at = std::max(seconds_since(t0), o.time_limit - reserve);
      deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(stop_at));
      cuts.set_deadline(deadline);
    }
  }
  CbcModel model(solver);
  OsiBabSolver characteristics;
  configure(model, characteristics, cuts, stop_at - seconds_since(t0), static_cast<bool>(L.st), o.node_limit);
  // Deviation: Cbc runs its tree search on one thread whatever `threads` says. Cbc 2.10's threaded
  // mode aborts with the lazy cone cuts of this model (assertion in CbcRowCuts::eraseRowCut,
  // called from CbcModel::moveToModel when the threads' cut pools are merged; reproduced with
  // `dodeca optimize --modules 4 --dof 4 --method mip --threads 2`). `threads` still drives the
  // warm-start search in the CLI.
  Handler handler(m, o, params, progress, t0, &out);
  handler.root_bound = root.bound;
  handler.stop_at = stop_at;
  model.passInEventHandler(&handler);
  if (!start_x.empty())
    model.setBestSolution(start_x.data(), static_cast<int>(start_x.size()), -start_x[static_cast<std::size_t>(L.r)]);
  // Cbc runs its root processing even with no time left; skip it then (the start and the root
  // LP bound are reported). Each LP of the root cut loop costs about as much as the root LP;
  // Cbc cannot stop inside one.
  CbcOutcome run;
  run.ran = !o.cancel.requested() &&
            stop_at - seconds_since(t0) > std::max(kMinBranchAndBoundSeconds, kRootLpRepeats * root.seconds);
  if (run.ran) model.branchAndBound();
  const auto* used = dynamic_cast<const Handler*>(model.getEventHandler());
  if (used) out.rejected = used->rejected;
  out.nodes = model.getNodeCount();
  const auto* gen = dynamic_cast<const ConeCuts*>(model.cutGenerator(0)->generator());
  out.cuts_added = (gen ? gen->added() : cuts.added()) + (used ? used->global_cuts : 0);
  const bool timed_out = (used && used->timed_out) || seconds_since(t0) >= stop_at;
  run.proven = run.ran && model.isProvenOptimal() && !timed_out;
  run.node_limited = run.ran && !run.proven && model.isNodeLimitReached();
  run.infeasible = run.ran && model.isProvenInfeasible() && !timed_out;
  // A valid bound: Cbc's once it has processed the root (nodes > 0 or finished), and the root LP.
  if (run.ran && (run.proven || model.getNodeCount() > 0)) {
    const double b = -model.getBestPossibleObjValue();
    if (std::isfinite(b) && std::abs(b) < kInf) {
      run.bound = b;
      run.has_bound = true;
    }
  }
  if (root.solved) {
    run.bound = run.has_bound ? std::min(run.bound, root.bound) : root.bound;
    run.has_bound = true;
  }
  if (model.bestSolution()) run.best_x.assign(model.bestSolution(), model.bestSolution() + model.getNumCols());
  return run;
}

void adopt_final_incumbent(const Model& m, const std::vector<double>& x, const MipOptions& o,
                           const ModuleParams& params, MipResult& out) {
  if (x.empty()) return;
  const auto best = decode(m.L, m.d, x.data());
  const Score s = score(best, params, o.objective, o.constraints, o.score);
  // Cbc's final incumbent is reported (its model value is the one the bound refers to) unless
  // an earlier incumbent scored better outside the model.
  if (s.feasible && (!out.found || s.merit >= out.score.merit - kOptimalAgreement * std::abs(out.score.merit))) {
    out.found = true;
    out.best = best;
    out.score = s;
    out.model_value = x[static_cast<std::size_t>(m.L.r)];
  }
  out.cone_violation = cone_violation(m.L, x.data(), params.u_min, params.u_max);
}

std::string check_hover_deflection(const Model& m, const MipOptions& o, const ModuleParams& params, MipResult& out) {
  if (!m.L.st || !out.found) return {};
  std::map<LatticePoint, int> site_index;
  for (int s = 0; s < m.L.N; ++s) site_index[m.d.sites[static_cast<std::size_t>(s)]] = s;
  std::vector<std::optional<ModuleSpec>> placement(static_cast<std::size_t>(m.L.N));
  for (const auto& x : out.best) placement[static_cast<std::size_t>(site_index.at(x.lattice))] = x;
  out.has_hover_deflection = true;
  out.model_hover_deflection = placement_deflection(m.L.st->ext, placement, params);
  out.hover_deflection = uniform_hover_deflection(out.best, params);
  const double lam = m.L.st->lambda;
  if (!std::isfinite(out.hover_deflection) || !std::isfinite(out.model_hover_deflection))
    return "; the hover deflection could not be computed (mechanism)";
  if (out.hover_deflection > lam * (1.0 + o.deflection_violation + kDeflectionAgreement))
    return "; its hover deflection recomputed by the structure library exceeds max_hover_deflection";
  if (std::abs(out.hover_deflection - out.model_hover_deflection) > kDeflectionAgreement * out.hover_deflection)
    return "; the model's hover deflection and the structure library's disagree";
  return {};
}

void classify(const CbcOutcome& run, const std::string& deflection_note, double minimax_tolerance, MipResult& out) {
  const bool proven = run.proven;
  if (run.infeasible || (proven && run.best_x.empty())) {
    out.status = SolveStatus::kInfeasible;
    // A proof for the model's sites only: a vehicle of n modules may exist that does not fit them.
    out.message = out.sites > 0 ? "the model is infeasible: no configuration on its " + std::to_string(out.sites) +
                                      " sites satisfies the constraints (a proof for these sites only: more sites may "
                                      "admit one)"
                                : "the model is infeasible: no configuration satisfies the constraints";
    out.bound = 0.0;
    return;
  }
  const bool limit_run = !run.proven && !run.infeasible;
  if (!out.found && run.interrupted) {
    out.status = SolveStatus::kInterrupted;
    out.message = "interrupted before any configuration was found";
    out.has_bound = run.has_bound;
    out.bound = run.has_bound ? run.bound : 0.0;
    return;
  }
  if (!out.found) {
    out.status = limit_run ? SolveStatus::kLimit : SolveStatus::kFailure;
    out.message = !limit_run        ? "Cbc stopped without a configuration"
                  : run.node_limited ? "node limit reached before any configuration was found"
                                     : "time limit reached before any configuration was found";
    out.has_bound = run.has_bound;
    out.bound = run.has_bound ? run.bound : 0.0;
    return;
  }
  out.has_bound = run.has_bound || proven;
  out.bound = proven ? std::max(run.has_bound ? run.bound : 0.0, out.model_value) : (run.has_bound ? run.bound : 0.0);
  if (out.has_bound) {
    out.bound = std::max(out.bound, out.score.value);
    out.gap = out.score.value > 0.0 ? (out.bound - out.score.value) / out.score.value : 0.0;
  }
  if (proven && deflection_note.empty() && out.gap <= minimax_tolerance + kOptimalAgreement) {
    out.status = SolveStatus::kOptimal;
    out.message = "optimal (Cbc proved the outer approximation's optimum; the exact value agrees)";
  } else if (proven) {
    out.status = SolveStatus::kFeasible;
    out.message = "Cbc finished; the exact value of its incumbent is below the model bound by the gap";
  } else if (run.interrupted) {
    out.status = SolveStatus::kInterrupted;
    out.message = "interrupted: best configuration found so far, gap to the bound reported";
  } else {
    out.status = SolveStatus::kLimit;
    out.message = std::string(run.node_limited ? "node" : "time") +
                  " limit reached: best configuration found, gap to the bound reported";
  }
  out.message += deflection_note;
}

}  // namespace dodeca::optimize::mip
