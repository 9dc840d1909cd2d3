// The deterministic polish of the search's best configuration.
#include "polish.hpp"

#include <cmath>

#include "dodeca/geometry/lattice.hpp"

namespace dodeca::optimize::annealing {

namespace {

/// Relative improvement a polish move must bring.
constexpr double kPolishMinGain = 1e-9;

/// One round: the best single move of `cur` better than `cur_s` by kPolishMinGain (empty if
/// none), each candidate counted against `budget`. Once `stop()` holds no further candidate is
/// scored (the best so far is returned): at 100 modules one round scores thousands of candidates,
/// seconds of work that would otherwise overrun the time limit.
template <class Stop>
std::vector<ModuleSpec> best_neighbour(SearchContext& ctx, const std::vector<ModuleSpec>& cur, Score& best_ns,
                                       long long& budget, const Stop& stop) {
  const SearchOptions& o = ctx.options;
  std::vector<ModuleSpec> best_n;
  LawsonHint base;
  (void)score(cur, ctx.params, o.objective, o.constraints, ctx.loose, &base);
  bool stopped = false;
  // A rotor or spin change of a feasible `cur` keeps its shape and every wake but the module's own.
  const bool feasible = best_ns.feasible;
  auto consider = [&](const std::vector<ModuleSpec>& m, const KnownChecks& known = {}) {
    if (budget <= 0 || stopped || (stopped = stop())) return;
    --budget;
    ++ctx.evaluations;
    const double floor = best_ns.merit + kPolishMinGain * std::abs(best_ns.merit);
    LawsonHint h{base.weights, ctx.maximise ? std::max(floor, 0.0) : 0.0};
    const Score s = score(m, ctx.params, o.objective, o.constraints, ctx.loose, &h, feasible ? known : KnownChecks{});
    if (s.feasible && !s.cut_off && s.merit > floor) {
      best_ns = s;
      best_n = m;
    }
  };
  const std::size_t n = cur.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (int a : ctx.allowed) {
      if (a == cur[i].rotor) continue;
      auto m = cur;
      m[i].rotor = a;
      consider(m, {true, {static_cast<int>(i), -1}});
    }
    auto m = cur;
    m[i].spin = m[i].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
    consider(m, {true, {-1, -1}});
    if (n > 1 && connected_without(cur, i)) {
      for (const auto& st : relocation_sites(cur, i)) {
        auto mm = cur;
        mm[i].lattice = st;
        consider(mm);
      }
    }
    if (n > 2)
      for (std::size_t j : neighbours_of(cur, i)) {
        const std::vector<char> moved = branch_of(cur, i, j);
        for (const auto& d : geometry::neighbour_offsets()) {
          auto mm = cur;
          if (shift(mm, moved, d)) consider(mm);
        }
      }
  }
  return best_n;
}

}  // namespace

long long neighbourhood_size(const SearchContext& ctx, const std::vector<ModuleSpec>& cur) {
  // The candidates best_neighbour generates, counted the same way without scoring them.
  const std::size_t n = cur.size();
  long long count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a : ctx.allowed) count += a != cur[i].rotor;
    ++count;  // spin
    if (n > 1 && connected_without(cur, i)) count += static_cast<long long>(relocation_sites(cur, i).size());
    if (n > 2) count += static_cast<long long>(neighbours_of(cur, i).size() * geometry::neighbour_offsets().size());
  }
  return count;
}

bool polish(SearchContext& ctx, std::vector<ModuleSpec>& cur, Score& cur_s, double& time_to_best, double deadline) {
  // Large n: one round costs n × (rotors + frontier sites + 12 × neighbours) scores.
  long long budget = ctx.options.iterations;
  if (deadline == 0.0) deadline = ctx.options.time_limit > 0.0 ? ctx.options.time_limit : -1.0;
  auto out_of_time = [&] { return ctx.options.cancel.requested() || (deadline > 0.0 && ctx.elapsed() > deadline); };
  bool cut = false;  // a neighbourhood was left unfinished: no claim of a local optimum
  auto stop = [&] { return cut = cut || out_of_time(); };
  bool improved = true;
  while (improved && budget > 0 && !out_of_time()) {
    Score best_ns = cur_s;
    std::vector<ModuleSpec> best_n = best_neighbour(ctx, cur, best_ns, budget, stop);
    improved = !best_n.empty();
    if (improved) {
      cur = std::move(best_n);
      cur_s = best_ns;
      time_to_best = ctx.elapsed();
    }
  }
  return !improved && budget > 0 && !cut;
}

}  // namespace dodeca::optimize::annealing
