#include "dodeca/optimize/search.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::optimize {

namespace {

using Clock = std::chrono::steady_clock;

/// Deterministic helpers on mt19937_64 (its raw output is specified by the standard, unlike the
/// distributions), so results do not depend on the standard library.
struct Rng {
  explicit Rng(unsigned long long seed) : g(seed) {}
  std::mt19937_64 g;
  std::size_t below(std::size_t k) { return static_cast<std::size_t>(g() % k); }
  double unit() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
};

/// Check progress/time every this many iterations.
constexpr long long kCheckEvery = 32;
/// Seconds between progress reports.
constexpr double kProgressPeriod = 0.5;
/// Temperature (in violation units) of the feasibility-repair walk.
constexpr double kRepairTemperature = 0.3;
/// Floor of the violation that scales the repair temperature below one unit.
constexpr double kMinRepairScale = 1e-3;
/// Relative improvement a polish move must bring.
constexpr double kPolishMinGain = 1e-9;
/// Smallest uniform draw of the Metropolis test (keeps log finite).
constexpr double kMinUniform = 1e-300;
/// Floor of |merit| in the temperature scale (a zero-merit start still gets a temperature).
constexpr double kMinTemperatureScale = 1e-12;
/// Fewest annealing iterations an exploration start gets (shorter coolings rank basins badly).
constexpr long long kMinExploreIterations = 1000;

bool connected_without(const std::vector<ModuleSpec>& m, std::size_t skip) {
  std::vector<LatticePoint> pts;
  pts.reserve(m.size());
  for (const auto& s : m) pts.push_back(s.lattice);
  return is_connected(pts, static_cast<int>(skip));
}

/// Free lattice sites adjacent to the modules other than `skip`, without skip's own site: where
/// module `skip` can be relocated (ordered, so the draw from it is reproducible).
std::set<LatticePoint> relocation_sites(const std::vector<ModuleSpec>& m, std::size_t skip) {
  std::set<LatticePoint> occ;
  for (std::size_t k = 0; k < m.size(); ++k)
    if (k != skip) occ.insert(m[k].lattice);
  std::set<LatticePoint> frontier;
  for (const auto& q : occ)
    for (const auto& d : geometry::neighbour_offsets()) {
      const LatticePoint s = geometry::operator+(q, d);
      if (!occ.count(s) && s != m[skip].lattice) frontier.insert(s);
    }
  return frontier;
}

/// A proposed move: the candidate state, and the element whose rotor and spin are to be refitted
/// (chosen as the best of every allowed rotor and spin at its new site), or −1.
struct Move {
  std::vector<ModuleSpec> candidate;
  int refit = -1;
};

/// Branch shift: the part of the vehicle hanging at module i off its neighbour j (the component
/// of i once j is removed; or the rest, whichever is smaller) moves by one lattice offset with
/// its rotors and spins. An arm of a tree-like vehicle gets longer, shorter or turns in one step,
/// keeping the rotor pattern that made it good; single-module relocations would have to pass
/// through many poor intermediate states for the same change.
std::vector<char> branch_of(const std::vector<ModuleSpec>& c, std::size_t i, std::size_t j) {
  const std::size_t n = c.size();
  std::vector<char> moved(n, 0);
  std::vector<std::size_t> stack{i};
  moved[i] = 1;
  std::size_t count = 1;
  while (!stack.empty()) {
    const std::size_t a = stack.back();
    stack.pop_back();
    for (std::size_t k = 0; k < n; ++k)
      if (!moved[k] && k != j && geometry::are_neighbours(c[a].lattice, c[k].lattice)) {
        moved[k] = 1;
        ++count;
        stack.push_back(k);
      }
  }
  if (2 * count > n)  // the complement is the same change up to a translation of the whole
    for (auto& f : moved) f = !f;
  return moved;
}

/// The modules of `moved` shifted by d; false if they overlap the rest or the result is
/// disconnected.
bool shift(std::vector<ModuleSpec>& c, const std::vector<char>& moved, const LatticePoint& d) {
  std::set<LatticePoint> rest;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (!moved[k]) rest.insert(c[k].lattice);
  std::vector<LatticePoint> pts;
  pts.reserve(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (moved[k]) {
      c[k].lattice = geometry::operator+(c[k].lattice, d);
      if (rest.count(c[k].lattice)) return false;
    }
    pts.push_back(c[k].lattice);
  }
  return is_connected(pts);
}

/// Neighbours of module i in the vehicle (ascending).
std::vector<std::size_t> neighbours_of(const std::vector<ModuleSpec>& c, std::size_t i) {
  std::vector<std::size_t> nb;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (k != i && geometry::are_neighbours(c[i].lattice, c[k].lattice)) nb.push_back(k);
  return nb;
}

/// A random branch shift (module, neighbour, offset drawn uniformly).
bool shift_branch(std::vector<ModuleSpec>& c, Rng& rng) {
  const std::size_t i = rng.below(c.size());
  const std::vector<std::size_t> nb = neighbours_of(c, i);
  if (nb.empty()) return false;
  const std::size_t j = nb[rng.below(nb.size())];
  const auto& offsets = geometry::neighbour_offsets();
  return shift(c, branch_of(c, i, j), offsets[rng.below(offsets.size())]);
}

std::optional<Move> propose(const std::vector<ModuleSpec>& cur, const std::vector<int>& allowed, Rng& rng) {
  Move mv{cur, -1};
  std::vector<ModuleSpec>& c = mv.candidate;
  const std::size_t n = c.size();
  // 3/9 relocate (+refit), 3/9 rotor, 1/9 spin, 1/9 swap, 1/9 branch shift.
  const std::size_t kind = rng.below(9);
  if (kind == 8) {
    if (n < 3 || !shift_branch(c, rng)) return std::nullopt;
    return mv;
  }
  if (kind < 3 && n > 1) {
    const std::size_t i = rng.below(n);
    if (!connected_without(c, i)) return std::nullopt;
    const std::set<LatticePoint> frontier = relocation_sites(c, i);
    if (frontier.empty()) return std::nullopt;
    auto it = frontier.begin();
    std::advance(it, static_cast<long>(rng.below(frontier.size())));
    c[i].lattice = *it;
    // A module moved with its old rotor rarely fits its new site (wake, arm): refit it.
    mv.refit = static_cast<int>(i);
    return mv;
  }
  if (kind < 6) {
    const std::size_t i = rng.below(n);
    const int r = allowed[rng.below(allowed.size())];
    if (r == c[i].rotor) return std::nullopt;
    c[i].rotor = r;
    return mv;
  }
  if (kind == 6) {
    const std::size_t i = rng.below(n);
    c[i].spin = c[i].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
    return mv;
  }
  if (n < 2) return std::nullopt;
  const std::size_t i = rng.below(n), j = rng.below(n);
  if (i == j || (c[i].rotor == c[j].rotor && c[i].spin == c[j].spin)) return std::nullopt;
  std::swap(c[i].rotor, c[j].rotor);
  std::swap(c[i].spin, c[j].spin);
  return mv;
}

std::vector<ModuleSpec> normalised(std::vector<ModuleSpec> m) {
  if (m.empty()) return m;
  const LatticePoint o = m.front().lattice;
  for (auto& s : m) s.lattice = geometry::operator-(s.lattice, o);
  return m;
}

struct Shared {
  std::mutex mutex;
  Clock::time_point start;
  double last_report = -1.0;
  bool has_best = false;
  double best_value = 0.0;
  double best_merit = -std::numeric_limits<double>::infinity();
  std::atomic<long long> evaluations{0};
  std::atomic<bool> out_of_time{false};
};

struct ChainResult {
  bool found = false;
  std::vector<ModuleSpec> best;
  Score score;
  double time_to_best = 0.0;
  bool hit_limit = false;
  std::string start_failure;  ///< why the least violating start of the repair walks was infeasible
};

double elapsed(const Shared& sh) {
  return std::chrono::duration<double>(Clock::now() - sh.start).count();
}

}  // namespace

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
  Rng rng(seed);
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
  const std::vector<int> allowed =
      options.constraints.allowed_rotors.empty() ? upward_rotors() : options.constraints.allowed_rotors;
  ScoreOptions loose = options.score;
  loose.minimax_tolerance = std::max(options.search_tolerance, options.score.minimax_tolerance);
  loose.minimax_max_iterations = std::min(options.search_lawson_iterations, options.score.minimax_max_iterations);
  Shared sh;
  sh.start = Clock::now();
  const int T = options.threads;
  std::vector<ChainResult> results(static_cast<std::size_t>(T));

  auto report = [&](bool force) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(sh.mutex);
    const double t = elapsed(sh);
    if (!force && t - sh.last_report < kProgressPeriod) return;
    sh.last_report = t;
    Progress pr;
    pr.seconds = t;
    pr.has_incumbent = sh.has_best;
    pr.incumbent = sh.best_value;
    pr.nodes = sh.evaluations.load();
    pr.phase = "search";
    progress(pr);
  };
  auto time_up = [&]() {
    if (options.time_limit > 0.0 && elapsed(sh) > options.time_limit) sh.out_of_time = true;
    if (options.cancel.requested()) sh.out_of_time = true;
    return sh.out_of_time.load();
  };

  const bool maximise = is_maximised(options.objective);

  auto chain = [&](int t) {
    Rng rng(options.seed + static_cast<unsigned long long>(t) * 0x9E3779B97F4A7C15ULL);
    ChainResult& res = results[static_cast<std::size_t>(t)];
    long long chain_evaluations = 0;  // this chain's own count (deterministic, unlike the shared one)
    auto eval = [&](const std::vector<ModuleSpec>& m, LawsonHint* hint) {
      ++sh.evaluations;
      ++chain_evaluations;
      return score(m, params, options.objective, options.constraints, loose, hint);
    };
    auto improve_best = [&](const std::vector<ModuleSpec>& state, const Score& sc) {
      if (res.found && sc.merit <= res.score.merit) return;
      res.found = true;
      res.best = state;
      res.score = sc;
      res.time_to_best = elapsed(sh);
      std::lock_guard<std::mutex> lock(sh.mutex);
      if (sc.merit > sh.best_merit) {
        sh.best_merit = sc.merit;
        sh.best_value = sc.value;
        sh.has_best = true;
      }
    };
    // Constraint violations of a start are walked down by the annealing moves (infeasible
    // candidates ranked by violation_measure) until it is feasible; false if that fails.
    // The least violating state the repair walks reached, for the message when none succeeds.
    double least_violation = std::numeric_limits<double>::infinity();
    auto note_violation = [&](const Score& sc) {
      if (sc.feasible || sc.violation >= least_violation) return;
      least_violation = sc.violation;
      res.start_failure = sc.reason;
    };
    auto repair = [&](std::vector<ModuleSpec>& cur, Score& cur_s, long long attempts) {
      if (!cur_s.feasible) cur_s.violation = violation_measure(cur, params, options.constraints);
      note_violation(cur_s);
      std::vector<std::array<int, 2>> wakes;
      if (options.constraints.wake) wakes = wake_violations(cur, params, options.constraints.wake_disc_radius_m);
      for (long long a = 0; !cur_s.feasible && a < attempts; ++a) {
        if (a % kCheckEvery == 0 && time_up()) break;
        std::optional<Move> mv;
        if (!wakes.empty() && rng.below(2) == 0) {
          // Targeted: re-aim the rotor of a module whose wake covers another (large n has many).
          mv = Move{cur, -1};
          const int y = wakes[rng.below(wakes.size())][1];
          mv->candidate[static_cast<std::size_t>(y)].rotor = allowed[rng.below(allowed.size())];
        } else {
          mv = propose(cur, allowed, rng);
        }
        if (!mv) continue;
        auto& cand = mv->candidate;
        if (mv->refit >= 0 && rng.below(2) == 0)
          cand[static_cast<std::size_t>(mv->refit)].rotor = allowed[rng.below(allowed.size())];
        Score sc = eval(cand, nullptr);
        if (!sc.feasible) sc.violation = violation_measure(cand, params, options.constraints);
        const double dv = sc.feasible ? -1e300 : sc.violation - cur_s.violation;
        // Below one violation unit only fractional terms remain (a relative authority shortfall,
        // the deflection term 1 − λ/d): the temperature scales with them, or the walk would not
        // feel their gradient.
        const double temperature = kRepairTemperature * std::min(1.0, std::max(cur_s.violation, kMinRepairScale));
        if (dv <= 0.0 || rng.unit() < std::exp(-dv / temperature)) {
          cur = std::move(cand);
          cur_s = sc;
          note_violation(cur_s);
          if (options.constraints.wake) wakes = wake_violations(cur, params, options.constraints.wake_disc_radius_m);
        }
      }
      return cur_s.feasible;
    };
    auto random_rotors = [&](const std::vector<LatticePoint>& pts) {
      std::vector<ModuleSpec> m;
      for (std::size_t i = 0; i < pts.size(); ++i)
        m.push_back({pts[i], allowed[rng.below(allowed.size())], i % 2 == 0 ? Spin::kCW : Spin::kCCW});
      return m;
    };
    // The chain's current state; its Lawson weights warm-start the scoring of its neighbours.
    struct ChainState {
      std::vector<ModuleSpec> cur;
      Score score;
      VectorX weights;
    };
    auto make_state = [&](const std::vector<ModuleSpec>& m) {
      ChainState rp;
      rp.cur = m;
      LawsonHint h;
      rp.score = eval(m, &h);
      rp.weights = h.weights;
      return rp;
    };
    // One Metropolis step at temperature `temp`. The uniform is drawn first, so a candidate is
    // accepted iff merit ≥ threshold, and one whose certified upper bound falls below the
    // threshold is cut off early (the same decision, fewer Lawson iterations).
    auto step = [&](ChainState& rp, double temp) {
      auto mv = propose(rp.cur, allowed, rng);
      if (!mv) return;
      const double threshold = rp.score.merit + temp * std::log(std::max(rng.unit(), kMinUniform));
      LawsonHint hint;
      std::vector<ModuleSpec> chosen;
      Score chosen_s;
      VectorX chosen_w;
      auto try_candidate = [&](std::vector<ModuleSpec>& cand, double floor) {
        hint.weights = rp.weights;
        hint.stop_below = maximise ? std::max(floor, 0.0) : 0.0;
        const Score sc = eval(cand, &hint);
        if (!sc.feasible || sc.cut_off || sc.merit < floor) return;
        chosen = cand;
        chosen_s = sc;
        chosen_w = hint.weights;
      };
      if (mv->refit < 0) {
        try_candidate(mv->candidate, threshold);
      } else {
        // Relocation: the best rotor and spin for the module at its new site.
        auto& cand = mv->candidate;
        ModuleSpec& m = cand[static_cast<std::size_t>(mv->refit)];
        for (int a : allowed)
          for (Spin sp : {Spin::kCW, Spin::kCCW}) {
            m.rotor = a;
            m.spin = sp;
            try_candidate(cand, chosen.empty() ? threshold : std::max(threshold, chosen_s.merit));
          }
      }
      if (chosen.empty()) return;
      rp.cur = std::move(chosen);
      rp.score = chosen_s;
      rp.weights = std::move(chosen_w);
      improve_best(rp.cur, rp.score);
    };
    // Simulated annealing: geometric cooling from initial_temperature·|merit| by
    // final_temperature_ratio, `restarts` times, each restart re-heated from the chain's best
    // (`res`, kept by improve_best for the start and every accepted state).
    auto anneal = [&](const std::vector<ModuleSpec>& start, long long iterations, int restarts) {
      ChainState rp = make_state(start);
      const long long per = std::max<long long>(1, iterations / restarts);
      for (int r = 0; r < restarts; ++r) {
        if (r > 0) rp = make_state(res.best);
        const double T0 = options.initial_temperature * std::max(std::abs(rp.score.merit), kMinTemperatureScale);
        for (long long it = 0; it < per; ++it) {
          if (it % kCheckEvery == 0) {
            if (time_up()) {
              res.hit_limit = true;
              return;
            }
            if (t == 0) report(false);
          }
          if (options.target > 0.0 && res.found &&
              (maximise ? res.score.value >= options.target : res.score.value <= options.target))
            return;
          step(rp, T0 * std::pow(options.final_temperature_ratio, static_cast<double>(it) / per));
        }
      }
    };

    // Start: given, or grown at random, then repaired. Should half the repair budget not
    // suffice (large n: a random multi-layer blob has many modules in wakes), restart from a
    // flat animal with every rotor vertical, which has no wake pair and hovers, so the walk
    // only has to tilt rotors until the DOF is reached.
    auto grow_start = [&](std::vector<ModuleSpec>& cur, Score& cur_s) {
      cur = options.start ? *options.start
                          : random_rotors(random_animal(options.modules, rng.g(), options.constraints.max_layers));
      cur_s = eval(cur, nullptr);
      if (!repair(cur, cur_s, options.start ? options.start_attempts : options.start_attempts / 2) &&
          !options.start && !sh.out_of_time.load()) {
        const int up = geometry::up_direction();
        if (std::find(allowed.begin(), allowed.end(), up) != allowed.end()) {
          cur = random_rotors(random_animal(options.modules, rng.g(), 1));
          for (auto& m : cur) m.rotor = up;
        } else {
          cur = random_rotors(random_animal(options.modules, rng.g(), options.constraints.max_layers));
        }
        cur_s = eval(cur, nullptr);
        (void)repair(cur, cur_s, options.start_attempts - options.start_attempts / 2);
      }
      return cur_s.feasible;
    };
    std::vector<ModuleSpec> cur;
    Score cur_s;
    if (!grow_start(cur, cur_s)) {
      res.hit_limit = sh.out_of_time.load();
      return;
    }
    improve_best(cur, cur_s);
    // Exploration: `explore_starts` independent starts, each cooled once, share the first
    // `explore_share` of the budget; the chain then anneals with restarts from the best of them.
    // The basin a chain settles in is set early, so sampling several basins first pays. Skipped
    // when a start costs more candidates than its cooling would get (large n) or is given.
    const long long start_cost = chain_evaluations;
    long long left = options.iterations;
    const long long per_start =
        static_cast<long long>(options.explore_share * static_cast<double>(options.iterations)) /
        options.explore_starts;
    if (!options.start && options.explore_starts > 1 && per_start >= kMinExploreIterations &&
        start_cost <= per_start) {
      for (int k = 0; k < options.explore_starts && !sh.out_of_time.load(); ++k) {
        if (k > 0) {  // start 0 is the one grown above
          if (!grow_start(cur, cur_s)) continue;
          improve_best(cur, cur_s);
        }
        anneal(cur, per_start, 1);
        left -= per_start;
      }
    }
    anneal(res.best, std::max<long long>(left, 1), options.restarts);
  };

  std::vector<std::thread> pool;
  for (int t = 1; t < T; ++t) pool.emplace_back(chain, t);
  chain(0);
  for (auto& th : pool) th.join();

  SearchResult out;
  out.evaluations = sh.evaluations.load();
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
    out.seconds = elapsed(sh);
    return out;
  }
  const auto& r = results[static_cast<std::size_t>(best)];
  // Deterministic polish: steepest ascent over every single move (rotor, spin, relocation, branch
  // shift) of the best configuration, repeated while it improves, within a budget of `iterations`
  // candidates (large n: one round costs n × (rotors + frontier sites + 12 × neighbours) scores)
  // and the time limit.
  std::vector<ModuleSpec> cur = r.best;
  Score cur_s = r.score;
  double ttb = r.time_to_best;
  long long polish_budget = options.iterations;
  for (bool improved = true; improved && polish_budget > 0 && !time_up();) {
    improved = false;
    std::vector<ModuleSpec> best_n;
    Score best_ns = cur_s;
    LawsonHint base;
    (void)score(cur, params, options.objective, options.constraints, loose, &base);
    auto consider = [&](const std::vector<ModuleSpec>& m) {
      if (polish_budget <= 0) return;
      --polish_budget;
      ++sh.evaluations;
      const double floor = best_ns.merit + kPolishMinGain * std::abs(best_ns.merit);
      LawsonHint h{base.weights, maximise ? std::max(floor, 0.0) : 0.0};
      const Score s = score(m, params, options.objective, options.constraints, loose, &h);
      if (s.feasible && !s.cut_off && s.merit > floor) {
        best_ns = s;
        best_n = m;
      }
    };
    const std::size_t n = cur.size();
    for (std::size_t i = 0; i < n; ++i) {
      for (int a : allowed) {
        if (a == cur[i].rotor) continue;
        auto m = cur;
        m[i].rotor = a;
        consider(m);
      }
      auto m = cur;
      m[i].spin = m[i].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
      consider(m);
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
    if (!best_n.empty()) {
      cur = best_n;
      cur_s = best_ns;
      ttb = elapsed(sh);
      improved = true;
    }
  }
  out.best = normalised(cur);
  out.score = score(out.best, params, options.objective, options.constraints, options.score);  // tight re-score
  out.time_to_best = ttb;
  if (options.cancel.requested()) {
    out.status = SolveStatus::kInterrupted;
    out.message = "interrupted; best configuration found so far returned";
  } else {
    out.status = any_limit ? SolveStatus::kLimit : SolveStatus::kFeasible;
    out.message = any_limit ? "time limit reached; best configuration found returned" : "heuristic search finished";
  }
  out.seconds = elapsed(sh);
  report(true);
  return out;
}

}  // namespace dodeca::optimize
