// The annealing search: chains on threads, the best over chains, the deterministic polish.
#include "dodeca/optimize/search.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <thread>

#include "dodeca/geometry/lattice.hpp"
#include "annealing/chain.hpp"
#include "annealing/continuation_pool.hpp"
#include "annealing/polish.hpp"

namespace dodeca::optimize {

std::string SearchOptions::validate() const {
  if (modules < 1 || modules > 1000) return "--modules: expected 1..1000, got " + std::to_string(modules);
  if (threads < 1 || threads > 256) return "--threads: expected 1..256, got " + std::to_string(threads);
  if (iterations < 1) return "--iterations: must be >= 1";
  if (rounds < 0) return "--rounds: expected >= 0 (0: until --time-limit), got " + std::to_string(rounds);
  if (rounds == 0 && !(time_limit > 0.0)) return "--rounds 0 (until the time limit) needs --time-limit > 0";
  if (restarts < 1) return "restarts: must be >= 1";
  if (explore_starts < 1) return "explore_starts: must be >= 1";
  if (!(explore_share >= 0.0 && explore_share < 1.0)) return "explore_share: expected [0, 1)";
  if (!(initial_temperature > 0.0) || !(final_temperature_ratio > 0.0) || final_temperature_ratio >= 1.0)
    return "initial_temperature/final_temperature_ratio: need > 0 and ratio < 1";
  if (!(search_tolerance > 0.0)) return "search_tolerance: must be > 0";
  if (search_lawson_iterations < 1) return "search_lawson_iterations: must be >= 1";
  if (!(time_limit >= 0.0) || !std::isfinite(time_limit)) return "--time-limit: must be finite and >= 0";
  if (start && static_cast<int>(start->size()) != modules) return "start: must have --modules modules";
  if (start_attempts < 1) return "start_attempts: must be >= 1";
  if (std::string w = constraints.validate(); !w.empty()) return w;
  return score.validate();
}

std::vector<LatticePoint> random_animal(int n, unsigned long long seed, int max_layers) {
  annealing::Rng rng(seed);
  std::vector<LatticePoint> pts{{0, 0, 0}};
  std::set<LatticePoint> occ{{0, 0, 0}};
  const bool flat_bias = rng.below(2) == 0;
  while (static_cast<int>(pts.size()) < n) {
    std::vector<LatticePoint> frontier;
    for (const auto& q : pts)
      for (const auto& d : geometry::neighbour_offsets()) {
        const LatticePoint s = geometry::operator+(q, d);
        if (occ.count(s)) continue;
        const int layer = geometry::layer_of(s);
        if (max_layers > 0 && (layer < 0 || layer >= max_layers)) continue;
        if (flat_bias && layer != 0 && rng.below(4) != 0) continue;
        frontier.push_back(s);
      }
    if (frontier.empty()) break;
    const LatticePoint s = frontier[rng.below(frontier.size())];
    if (occ.insert(s).second) pts.push_back(s);
  }
  return pts;
}

namespace {

/// After the time limit, the final polish of a round cut by it may run this share of the limit
/// longer (at least kPolishGraceSeconds): the anytime search always ends at the limit, and its
/// incumbent should still be a local optimum.
constexpr double kPolishGraceShare = 0.05;
constexpr double kPolishGraceSeconds = 1.0;

/// What the rounds of one search accumulate.
struct RoundsState {
  Incumbent incumbent;
  Score score;               ///< score of incumbent.best at the chains' tolerance
  bool any_limit = false;    ///< a chain was cut by the time limit (or cancelled)
  std::string start_failure; ///< chain 0's closest repaired start of round 0 (when nothing was found)
  int rounds = 0;
  bool polished = false;     ///< the incumbent is a local optimum of the polish moves
  annealing::ContinuationPool pool;  ///< the chains' results, each continued at most once
  double round_seconds = 0.0;        ///< longest round not cut by the time limit
};

/// Polishes the incumbent (polish.hpp) until `deadline` (0: the time limit).
void polish_incumbent(annealing::SearchContext& ctx, RoundsState& st, double deadline) {
  if (!st.incumbent.found || st.polished) return;
  const std::vector<ModuleSpec> before = st.incumbent.best;
  st.polished = annealing::polish(ctx, st.incumbent.best, st.score, st.incumbent.time_to_best, deadline);
  st.incumbent.merit = st.score.merit;
  if (st.incumbent.best != before) st.pool.improve(before, st.incumbent.best, st.incumbent.merit);
}

/// Which result each chain of round r continues (an index into the pool), or none (a fresh
/// start). From round 1 on, chain t continues when t + r is odd: the best result not yet
/// continued (ContinuationPool::take), else it starts fresh. When the time left is shorter than a
/// round, every chain continues one (if there are enough): a fresh chain cut by the limit rarely
/// gets past its exploration, a continuation improves from its first cooling on.
std::vector<std::optional<std::size_t>> continuation_plan(const annealing::SearchContext& ctx, int r, RoundsState& st) {
  const SearchOptions& o = ctx.options;
  std::vector<std::optional<std::size_t>> plan(static_cast<std::size_t>(o.threads));
  if (r == 0 || !st.incumbent.found) return plan;
  const bool last = o.time_limit > 0.0 && st.round_seconds > 0.0 && ctx.elapsed() + st.round_seconds > o.time_limit;
  for (int t = 0; t < o.threads; ++t)
    if (last || (t + r) % 2 == 1) plan[static_cast<std::size_t>(t)] = st.pool.take(st.incumbent.merit);
  return plan;
}

/// One round: `threads` chains, each from a fresh start or continuing a result of an earlier
/// round (continuation_plan). The round's best replaces the incumbent if better (ties: the
/// incumbent, then the lowest chain); its results join the pool.
void run_round(annealing::SearchContext& ctx, int r, RoundsState& st) {
  const SearchOptions& o = ctx.options;
  const int T = o.threads;
  std::vector<annealing::ChainResult> results(static_cast<std::size_t>(T));
  const std::vector<std::optional<std::size_t>> plan = continuation_plan(ctx, r, st);
  // The pool is not touched while the chains run, so they start from its entries in place; the
  // merits are kept because adding the round's results may evict entries (and shift indices).
  std::vector<double> start_merit(static_cast<std::size_t>(T), 0.0);
  for (int t = 0; t < T; ++t)
    if (const auto& k = plan[static_cast<std::size_t>(t)]) start_merit[static_cast<std::size_t>(t)] = st.pool.merit(*k);
  auto chain = [&](int t) {
    const auto& k = plan[static_cast<std::size_t>(t)];
    annealing::Chain(ctx, t, results[static_cast<std::size_t>(t)], annealing::chain_seed(o.seed, t, r),
                     k ? &st.pool.config(*k) : nullptr)
        .run();
  };
  const double began = ctx.elapsed();
  std::vector<std::thread> pool;
  for (int t = 1; t < T; ++t) pool.emplace_back(chain, t);
  chain(0);
  for (auto& th : pool) th.join();
  ++st.rounds;
  if (!ctx.out_of_time.load()) st.round_seconds = std::max(st.round_seconds, ctx.elapsed() - began);
  if (r == 0) st.start_failure = results.front().start_failure;
  for (int t = 0; t < T; ++t) {
    const auto& res = results[static_cast<std::size_t>(t)];
    st.any_limit = st.any_limit || res.hit_limit;
    if (!res.found) continue;
    if (plan[static_cast<std::size_t>(t)])
      st.pool.add_continued(start_merit[static_cast<std::size_t>(t)], res.best, res.score.merit);
    else
      st.pool.add(res.best, res.score.merit);
    if (!st.incumbent.found || res.score.merit > st.incumbent.merit) {
      st.incumbent = {true, res.best, res.score.merit, res.time_to_best};
      st.score = res.score;
      st.polished = false;
    }
  }
}

/// Target value reached (SearchOptions::target).
bool target_reached(const annealing::SearchContext& ctx, const RoundsState& st) {
  const double target = ctx.options.target;
  if (!(target > 0.0) || !st.incumbent.found) return false;
  return ctx.maximise ? st.score.value >= target : st.score.value <= target;
}

/// The exchange between islands after a round; the adopted incumbent is re-scored here
/// (deterministically, so every island holds the same state). Returns true to stop.
bool exchange(annealing::SearchContext& ctx, RoundsState& st, bool stop) {
  const SearchOptions& o = ctx.options;
  const bool had = st.incumbent.found;
  const std::vector<ModuleSpec> mine = st.incumbent.best;
  const bool any_stop = o.exchange(st.incumbent, stop);
  if (st.incumbent.found && (!had || st.incumbent.best != mine)) {
    st.score = score(st.incumbent.best, ctx.params, o.objective, o.constraints, ctx.loose);
    st.incumbent.merit = st.score.merit;
    st.polished = false;
    ctx.offer_best(st.score);
    st.pool.add(st.incumbent.best, st.incumbent.merit);  // another island's best, to be continued here too
  }
  return any_stop;
}

}  // namespace

SearchResult search(const SearchOptions& options, const ModuleParams& params, const ProgressCallback& progress) {
  if (std::string why = options.validate(); !why.empty()) throw InputError(why);
  annealing::SearchContext ctx(options, params, progress);
  RoundsState st;
  for (int r = 0; options.rounds == 0 || r < options.rounds; ++r) {
    run_round(ctx, r, st);
    if (!ctx.out_of_time.load()) polish_incumbent(ctx, st, 0.0);
    // A round whose every chain used up its repair walk without a valid start ends the search:
    // that budget (start_attempts) is what "no valid configuration found" means.
    const bool nothing = !st.incumbent.found && !st.any_limit;
    bool stop = ctx.time_up() || target_reached(ctx, st) || nothing;
    if (options.exchange) stop = exchange(ctx, st, stop);
    if (stop) {
      st.any_limit = st.any_limit || ctx.out_of_time.load();
      break;
    }
  }
  SearchResult out;
  out.evaluations = ctx.evaluations.load();
  out.rounds = st.rounds;
  const bool interrupted = options.cancel.requested();
  if (!st.incumbent.found) {
    out.status = interrupted ? SolveStatus::kInterrupted : st.any_limit ? SolveStatus::kLimit : SolveStatus::kInfeasible;
    out.message = interrupted ? "interrupted before any valid configuration was found"
                  : st.any_limit ? "time limit reached before any valid configuration was found"
                               : "no valid configuration found: the repair walk of every chain (" +
                                     std::to_string(options.start_attempts) +
                                     " candidates each) left a constraint violated; chain 0 came closest with: " +
                                     st.start_failure;
    out.seconds = ctx.elapsed();
    return out;
  }
  const double limit = options.time_limit;
  polish_incumbent(ctx, st, limit > 0.0 ? limit + std::max(kPolishGraceSeconds, kPolishGraceShare * limit) : -1.0);
  double ttb = st.incumbent.time_to_best;
  out.best = annealing::normalised(st.incumbent.best);
  out.score = score(out.best, params, options.objective, options.constraints, options.score);  // tight re-score
  out.time_to_best = ttb;
  if (options.cancel.requested()) {
    out.status = SolveStatus::kInterrupted;
    out.message = "interrupted; best configuration found so far returned";
  } else {
    out.status = st.any_limit ? SolveStatus::kLimit : SolveStatus::kFeasible;
    out.message = !st.any_limit ? "heuristic search finished"
                  : options.rounds == 0
                      ? "time limit reached (the budget of the anytime search, " + std::to_string(st.rounds) +
                            " rounds); best configuration found returned"
                      : "time limit reached; best configuration found returned";
  }
  out.seconds = ctx.elapsed();
  ctx.report(true);
  return out;
}

}  // namespace dodeca::optimize
