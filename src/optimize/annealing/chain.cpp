// One annealing chain of the search: start, repair walk, exploration and annealing.
#include "chain.hpp"

#include <algorithm>
#include <cmath>

#include "dodeca/geometry/rotor_directions.hpp"
#include "polish.hpp"

namespace dodeca::optimize::annealing {

namespace {
/// Check progress/time every this many iterations.
constexpr long long kCheckEvery = 32;
/// Seconds between progress reports.
constexpr double kProgressPeriod = 0.5;
/// Temperature (in violation units) of the feasibility-repair walk.
constexpr double kRepairTemperature = 0.3;
/// Floor of the violation that scales the repair temperature below one unit.
constexpr double kMinRepairScale = 1e-3;
/// A feasible candidate of the repair walk always improves on an infeasible state.
constexpr double kFeasibleGain = -1e300;
/// Smallest uniform draw of the Metropolis test (keeps log finite).
constexpr double kMinUniform = 1e-300;
/// Floor of |merit| in the temperature scale (a zero-merit start still gets a temperature).
constexpr double kMinTemperatureScale = 1e-12;
/// Fewest annealing iterations an exploration start gets (shorter coolings rank basins badly).
constexpr long long kMinExploreIterations = 1000;
/// Seed stride between chains (the 64-bit golden ratio).
constexpr unsigned long long kChainSeedStride = 0x9E3779B97F4A7C15ULL;
/// Seed stride between rounds of the anytime search (an odd constant unrelated to the chains').
constexpr unsigned long long kRoundSeedStride = 0xD1B54A32D192ED03ULL;
}  // namespace

unsigned long long chain_seed(unsigned long long seed, int index, int round) {
  return seed + static_cast<unsigned long long>(index) * kChainSeedStride +
         static_cast<unsigned long long>(round) * kRoundSeedStride;
}

SearchContext::SearchContext(const SearchOptions& o, const ModuleParams& p, const ProgressCallback& progress)
    : options(o), params(p), allowed(o.constraints.allowed_rotors.empty() ? upward_rotors() : o.constraints.allowed_rotors),
      loose(o.score), maximise(is_maximised(o.objective)), progress_(progress), start_(Clock::now()) {
  loose.minimax_tolerance = std::max(o.search_tolerance, o.score.minimax_tolerance);
  loose.minimax_max_iterations = std::min(o.search_lawson_iterations, o.score.minimax_max_iterations);
}

double SearchContext::elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

bool SearchContext::time_up() {
  if (options.time_limit > 0.0 && elapsed() > options.time_limit) out_of_time = true;
  if (options.cancel.requested()) out_of_time = true;
  return out_of_time.load();
}

void SearchContext::report(bool force) {
  if (!progress_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double t = elapsed();
  if (!force && t - last_report_ < kProgressPeriod) return;
  last_report_ = t;
  Progress pr;
  pr.seconds = t;
  pr.has_incumbent = has_best_;
  pr.incumbent = best_value_;
  pr.nodes = evaluations.load();
  pr.phase = "search";
  progress_(pr);
}

void SearchContext::offer_best(const Score& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (s.merit > best_merit_) {
    best_merit_ = s.merit;
    best_value_ = s.value;
    has_best_ = true;
  }
}

Chain::Chain(SearchContext& ctx, int index, ChainResult& result, unsigned long long seed,
             const std::vector<ModuleSpec>* start)
    : ctx_(ctx), o_(ctx.options), start_(start ? start : (ctx.options.start ? &*ctx.options.start : nullptr)),
      t_(index), res_(result), rng_(seed) {}

Score Chain::eval(const std::vector<ModuleSpec>& m, LawsonHint* hint, const KnownChecks& known) {
  ++ctx_.evaluations;
  ++evaluations_;
  return score(m, ctx_.params, o_.objective, o_.constraints, ctx_.loose, hint, known);
}

void Chain::count_rejected(long long k) {
  ctx_.evaluations += k;
  evaluations_ += k;
}

void Chain::improve_best(const std::vector<ModuleSpec>& state, const Score& sc) {
  if (res_.found && sc.merit <= res_.score.merit) return;
  res_.found = true;
  res_.best = state;
  res_.score = sc;
  res_.time_to_best = ctx_.elapsed();
  ctx_.offer_best(sc);
}

void Chain::note_violation(const Score& sc) {
  if (sc.feasible || sc.violation >= least_violation_) return;
  least_violation_ = sc.violation;
  res_.start_failure = sc.reason;
}

std::optional<Move> Chain::repair_move(const std::vector<ModuleSpec>& cur, const std::vector<std::array<int, 2>>& wakes) {
  const auto& allowed = ctx_.allowed;
  if (!wakes.empty() && rng_.below(2) == 0) {
    // Targeted: re-aim the rotor of a module whose wake covers another (large n has many).
    Move mv{cur, -1, {}};
    const int y = wakes[rng_.below(wakes.size())][1];
    mv.candidate[static_cast<std::size_t>(y)].rotor = allowed[rng_.below(allowed.size())];
    return mv;
  }
  return propose(cur, allowed, rng_);
}

bool Chain::repair(std::vector<ModuleSpec>& cur, Score& cur_s, long long attempts) {
  // Constraint violations of a start are walked down by the annealing moves (infeasible
  // candidates ranked by violation_measure) until it is feasible; false if that fails.
  const auto& params = ctx_.params;
  const auto& allowed = ctx_.allowed;
  if (!cur_s.feasible) cur_s.violation = violation_measure(cur, params, o_.constraints);
  note_violation(cur_s);
  std::vector<std::array<int, 2>> wakes;
  if (o_.constraints.wake) wakes = wake_violations(cur, params, o_.constraints.wake_disc_radius_m);
  for (long long a = 0; !cur_s.feasible && a < attempts; ++a) {
    if (a % kCheckEvery == 0 && ctx_.time_up()) break;
    std::optional<Move> mv = repair_move(cur, wakes);
    if (!mv) continue;
    auto& cand = mv->candidate;
    if (mv->refit >= 0 && rng_.below(2) == 0)
      cand[static_cast<std::size_t>(mv->refit)].rotor = allowed[rng_.below(allowed.size())];
    Score sc = eval(cand, nullptr);
    if (!sc.feasible) sc.violation = violation_measure(cand, params, o_.constraints);
    const double dv = sc.feasible ? kFeasibleGain : sc.violation - cur_s.violation;
    // Below one violation unit only fractional terms remain (a relative authority shortfall,
    // the deflection term 1 − λ/d): the temperature scales with them, or the walk would not
    // feel their gradient.
    const double temperature = kRepairTemperature * std::min(1.0, std::max(cur_s.violation, kMinRepairScale));
    if (dv <= 0.0 || rng_.unit() < std::exp(-dv / temperature)) {
      cur = std::move(cand);
      cur_s = sc;
      note_violation(cur_s);
      if (o_.constraints.wake) wakes = wake_violations(cur, params, o_.constraints.wake_disc_radius_m);
    }
  }
  return cur_s.feasible;
}

std::vector<ModuleSpec> Chain::random_rotors(const std::vector<LatticePoint>& pts) {
  std::vector<ModuleSpec> m;
  for (std::size_t i = 0; i < pts.size(); ++i)
    m.push_back({pts[i], ctx_.allowed[rng_.below(ctx_.allowed.size())], i % 2 == 0 ? Spin::kCW : Spin::kCCW});
  return m;
}

Chain::State Chain::make_state(const std::vector<ModuleSpec>& m) {
  State rp;
  rp.cur = m;
  LawsonHint h;
  rp.score = eval(m, &h);
  rp.weights = h.weights;
  return rp;
}

void Chain::step(State& rp, double temp) {
  // One Metropolis step. The uniform is drawn first, so a candidate is accepted iff merit ≥
  // threshold, and one whose certified upper bound falls below the threshold is cut off early
  // (the same decision, fewer Lawson iterations).
  auto mv = propose(rp.cur, ctx_.allowed, rng_);
  if (!mv) return;
  const double threshold = rp.score.merit + temp * std::log(std::max(rng_.unit(), kMinUniform));
  LawsonHint hint;
  std::vector<ModuleSpec> chosen;
  Score chosen_s;
  VectorX chosen_w;
  auto try_candidate = [&](std::vector<ModuleSpec>& cand, double floor, const KnownChecks& known) {
    hint.weights = rp.weights;
    hint.stop_below = ctx_.maximise ? std::max(floor, 0.0) : 0.0;
    const Score sc = eval(cand, &hint, known);
    if (!sc.feasible || sc.cut_off || sc.merit < floor) return;
    chosen = cand;
    chosen_s = sc;
    chosen_w = hint.weights;
  };
  if (mv->refit < 0) {
    // The state is feasible (a repaired start or an accepted candidate), so the move's known
    // checks hold; tested rather than assumed, so an infeasible state would get every check.
    try_candidate(mv->candidate, threshold, rp.score.feasible ? mv->known : KnownChecks{});
  } else {
    // Relocation: the best rotor and spin for the module at its new site. The 2|allowed| refits
    // share the shape and every wake but the module's own, so those are checked once (and each
    // rotor's wake once for both spins); a refit that fails them counts as a rejected candidate.
    auto& cand = mv->candidate;
    const int k = mv->refit;
    ModuleSpec& m = cand[static_cast<std::size_t>(k)];
    const auto& cons = o_.constraints;
    const double R = cons.wake_disc_radius_m;
    const long long refits = 2 * static_cast<long long>(ctx_.allowed.size());
    m.rotor = ctx_.allowed.front();  // the shape check then holds for every refit, whatever the old rotor
    if (!shape_error(cand, cons).empty() || (cons.wake && first_wake_violation(cand, ctx_.params, R, k))) {
      count_rejected(refits);
      return;
    }
    const KnownChecks all_known{true, {-1, -1}};
    for (int a : ctx_.allowed) {
      m.rotor = a;
      if (cons.wake && first_wake_violation_from(cand, ctx_.params, R, k)) {
        count_rejected(2);
        continue;
      }
      for (Spin sp : {Spin::kCW, Spin::kCCW}) {
        m.spin = sp;
        try_candidate(cand, chosen.empty() ? threshold : std::max(threshold, chosen_s.merit), all_known);
      }
    }
  }
  if (chosen.empty()) return;
  rp.cur = std::move(chosen);
  rp.score = chosen_s;
  rp.weights = std::move(chosen_w);
  improve_best(rp.cur, rp.score);
}

void Chain::anneal(const std::vector<ModuleSpec>& start, long long iterations, int restarts) {
  // Geometric cooling from initial_temperature·|merit| by final_temperature_ratio, `restarts`
  // times, each restart re-heated from the chain's best (`res_`, kept by improve_best for the
  // start and every accepted state).
  State rp = make_state(start);
  const long long per = std::max<long long>(1, iterations / restarts);
  for (int r = 0; r < restarts; ++r) {
    if (r > 0) rp = make_state(res_.best);
    const double T0 = o_.initial_temperature * std::max(std::abs(rp.score.merit), kMinTemperatureScale);
    for (long long it = 0; it < per; ++it) {
      if (it % kCheckEvery == 0) {
        if (ctx_.time_up()) {
          res_.hit_limit = true;
          return;
        }
        if (t_ == 0) ctx_.report(false);
      }
      if (o_.target > 0.0 && res_.found &&
          (ctx_.maximise ? res_.score.value >= o_.target : res_.score.value <= o_.target))
        return;
      step(rp, T0 * std::pow(o_.final_temperature_ratio, static_cast<double>(it) / per));
    }
    // Polished only when one neighbourhood scan costs no more candidates than the cooling did:
    // at n = 12 a scan is about 600 candidates (omni-12: 597) against 4000-iteration restarts;
    // at n = 100 it is 10 000-20 000 and would crowd out the annealing, as it would the tiny
    // coolings of a small --iterations budget (sigma objectives: a frame analysis per candidate).
    if (o_.polish_coolings && neighbourhood_size(ctx_, rp.cur) <= per) polish_end(rp);
  }
}

void Chain::polish_end(const State& rp) {
  // A cooling ends near, not at, a local optimum: the polish's steepest ascent over all single
  // moves (branch shifts and relocations included) finishes it, so the chain's best and the
  // next restart compare basins by their optima (an iterated local search; measured on 16
  // seeds at 10 s it doubles how often the best known value is reached).
  std::vector<ModuleSpec> cur = rp.cur;
  Score cur_s = rp.score;
  double found_at = 0.0;
  (void)polish(ctx_, cur, cur_s, found_at);
  improve_best(cur, cur_s);
}

bool Chain::grow_start(std::vector<ModuleSpec>& cur, Score& cur_s) {
  // Given, or grown at random, then repaired. Should half the repair budget not suffice (large
  // n: a random multi-layer blob has many modules in wakes), restart from a flat animal with
  // every rotor vertical, which has no wake pair and hovers, so the walk only has to tilt rotors
  // until the DOF is reached.
  cur = start_ ? *start_ : random_rotors(random_animal(o_.modules, rng_.g(), o_.constraints.max_layers));
  cur_s = eval(cur, nullptr);
  if (!repair(cur, cur_s, start_ ? o_.start_attempts : o_.start_attempts / 2) && !start_ &&
      !ctx_.out_of_time.load()) {
    const int up = geometry::up_direction();
    if (std::find(ctx_.allowed.begin(), ctx_.allowed.end(), up) != ctx_.allowed.end()) {
      cur = random_rotors(random_animal(o_.modules, rng_.g(), 1));
      for (auto& m : cur) m.rotor = up;
    } else {
      cur = random_rotors(random_animal(o_.modules, rng_.g(), o_.constraints.max_layers));
    }
    cur_s = eval(cur, nullptr);
    (void)repair(cur, cur_s, o_.start_attempts - o_.start_attempts / 2);
  }
  return cur_s.feasible;
}

long long Chain::explore(std::vector<ModuleSpec>& cur, Score& cur_s, long long start_cost) {
  // `explore_starts` independent starts, each cooled once, share the first `explore_share` of the
  // budget. The basin a chain settles in is set early, so sampling several basins first pays.
  // Skipped when a start costs more candidates than its cooling would get (large n) or is given.
  long long left = o_.iterations;
  const long long per_start =
      static_cast<long long>(o_.explore_share * static_cast<double>(o_.iterations)) / o_.explore_starts;
  if (start_ || o_.explore_starts <= 1 || per_start < kMinExploreIterations || start_cost > per_start) return left;
  for (int k = 0; k < o_.explore_starts && !ctx_.out_of_time.load(); ++k) {
    if (k > 0) {  // start 0 is the one grown by run()
      if (!grow_start(cur, cur_s)) continue;
      improve_best(cur, cur_s);
    }
    anneal(cur, per_start, 1);
    left -= per_start;
  }
  return left;
}

void Chain::run() {
  std::vector<ModuleSpec> cur;
  Score cur_s;
  if (!grow_start(cur, cur_s)) {
    res_.hit_limit = ctx_.out_of_time.load();
    return;
  }
  improve_best(cur, cur_s);
  const long long left = explore(cur, cur_s, evaluations_);
  // Then annealing with restarts from the best of the explored starts.
  anneal(res_.best, std::max<long long>(left, 1), o_.restarts);
}

}  // namespace dodeca::optimize::annealing
