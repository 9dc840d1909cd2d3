// The annealing search: chains on threads, the best over chains, the deterministic polish.
#include "dodeca/optimize/search.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <thread>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/optimize/search/chain.hpp"
#include "dodeca/optimize/search/polish.hpp"

namespace dodeca::optimize {

std::string SearchOptions::validate() const {
  if (modules < 1 || modules > 1000) return "--modules: expected 1..1000, got " + std::to_string(modules);
  if (threads < 1 || threads > 256) return "--threads: expected 1..256, got " + std::to_string(threads);
  if (iterations < 1) return "--iterations: must be >= 1";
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

SearchResult search(const SearchOptions& options, const ModuleParams& params, const ProgressCallback& progress) {
  if (std::string why = options.validate(); !why.empty()) throw InputError(why);
  annealing::SearchContext ctx(options, params, progress);
  const int T = options.threads;
  std::vector<annealing::ChainResult> results(static_cast<std::size_t>(T));
  auto chain = [&](int t) { annealing::Chain(ctx, t, results[static_cast<std::size_t>(t)]).run(); };
  std::vector<std::thread> pool;
  for (int t = 1; t < T; ++t) pool.emplace_back(chain, t);
  chain(0);
  for (auto& th : pool) th.join();

  SearchResult out;
  out.evaluations = ctx.evaluations.load();
  int best = -1;
  bool any_limit = false;
  for (int t = 0; t < T; ++t) {
    const auto& r = results[static_cast<std::size_t>(t)];
    any_limit = any_limit || r.hit_limit;
    if (r.found && (best < 0 || r.score.merit > results[static_cast<std::size_t>(best)].score.merit)) best = t;
  }
  const bool interrupted = options.cancel.requested();
  if (best < 0) {
    out.status = interrupted ? SolveStatus::kInterrupted : any_limit ? SolveStatus::kLimit : SolveStatus::kInfeasible;
    out.message = interrupted ? "interrupted before any valid configuration was found"
                  : any_limit ? "time limit reached before any valid configuration was found"
                            : "no valid configuration found: the repair walk of every chain (" +
                                  std::to_string(options.start_attempts) +
                                  " candidates each) left a constraint violated; chain 0 came closest with: " +
                                  results.front().start_failure;
    out.seconds = ctx.elapsed();
    return out;
  }
  const auto& r = results[static_cast<std::size_t>(best)];
  std::vector<ModuleSpec> cur = r.best;
  Score cur_s = r.score;
  double ttb = r.time_to_best;
  annealing::polish(ctx, cur, cur_s, ttb);
  out.best = annealing::normalised(cur);
  out.score = score(out.best, params, options.objective, options.constraints, options.score);  // tight re-score
  out.time_to_best = ttb;
  if (options.cancel.requested()) {
    out.status = SolveStatus::kInterrupted;
    out.message = "interrupted; best configuration found so far returned";
  } else {
    out.status = any_limit ? SolveStatus::kLimit : SolveStatus::kFeasible;
    out.message = any_limit ? "time limit reached; best configuration found returned" : "heuristic search finished";
  }
  out.seconds = ctx.elapsed();
  ctx.report(true);
  return out;
}

}  // namespace dodeca::optimize
