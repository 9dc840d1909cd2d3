#include "dodeca/optimize/search.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "dodeca/geometry/lattice.hpp"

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
/// Relative improvement a polish move must bring.
constexpr double kPolishMinGain = 1e-9;

bool connected_without(const std::vector<ModuleSpec>& m, std::size_t skip) {
  std::vector<LatticePoint> pts;
  pts.reserve(m.size());
  for (std::size_t i = 0; i < m.size(); ++i)
    if (i != skip) pts.push_back(m[i].lattice);
  return pts.empty() || connected_components(pts).size() == 1;
}

std::optional<std::vector<ModuleSpec>> propose(const std::vector<ModuleSpec>& cur, const std::vector<int>& allowed,
                                               Rng& rng) {
  std::vector<ModuleSpec> c = cur;
  const std::size_t n = c.size();
  const std::size_t kind = rng.below(8);  // 3/8 relocate, 3/8 rotor, 1/8 spin, 1/8 swap
  if (kind < 3 && n > 1) {
    const std::size_t i = rng.below(n);
    if (!connected_without(c, i)) return std::nullopt;
    std::set<LatticePoint> occ;
    for (std::size_t k = 0; k < n; ++k)
      if (k != i) occ.insert(c[k].lattice);
    std::set<LatticePoint> frontier;
    for (const auto& q : occ)
      for (const auto& d : geometry::neighbour_offsets()) {
        const LatticePoint s = geometry::operator+(q, d);
        if (!occ.count(s) && s != c[i].lattice) frontier.insert(s);
      }
    if (frontier.empty()) return std::nullopt;
    auto it = frontier.begin();
    std::advance(it, static_cast<long>(rng.below(frontier.size())));
    c[i].lattice = *it;
    if (rng.below(2) == 0) c[i].rotor = allowed[rng.below(allowed.size())];
    return c;
  }
  if (kind < 6) {
    const std::size_t i = rng.below(n);
    const int r = allowed[rng.below(allowed.size())];
    if (r == c[i].rotor) return std::nullopt;
    c[i].rotor = r;
    return c;
  }
  if (kind == 6) {
    const std::size_t i = rng.below(n);
    c[i].spin = c[i].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
    return c;
  }
  if (n < 2) return std::nullopt;
  const std::size_t i = rng.below(n), j = rng.below(n);
  if (i == j || (c[i].rotor == c[j].rotor && c[i].spin == c[j].spin)) return std::nullopt;
  std::swap(c[i].rotor, c[j].rotor);
  std::swap(c[i].spin, c[j].spin);
  return c;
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
  if (!(initial_temperature > 0.0) || !(final_temperature_ratio > 0.0) || final_temperature_ratio >= 1.0)
    return "initial_temperature/final_temperature_ratio: need > 0 and ratio < 1";
  if (!(search_tolerance > 0.0)) return "search_tolerance: must be > 0";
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
    return sh.out_of_time.load();
  };

  auto chain = [&](int t) {
    Rng rng(options.seed + static_cast<unsigned long long>(t) * 0x9E3779B97F4A7C15ULL);
    ChainResult& res = results[static_cast<std::size_t>(t)];
    auto eval = [&](const std::vector<ModuleSpec>& m) {
      ++sh.evaluations;
      return score(m, params, options.objective, options.constraints, loose);
    };
    // Start: given, or grown at random; constraint violations are then walked down by the
    // annealing moves (infeasible candidates ranked by violation_measure) until feasible.
    std::vector<ModuleSpec> cur;
    Score cur_s;
    auto fresh = [&]() {
      const auto pts = random_animal(options.modules, rng.g(), options.constraints.max_layers);
      cur.clear();
      for (std::size_t i = 0; i < pts.size(); ++i)
        cur.push_back({pts[i], allowed[rng.below(allowed.size())], i % 2 == 0 ? Spin::kCW : Spin::kCCW});
      cur_s = eval(cur);
    };
    if (options.start) {
      cur = *options.start;
      cur_s = eval(cur);
    } else {
      fresh();
    }
    if (!cur_s.feasible) cur_s.violation = violation_measure(cur, params, options.constraints);
    for (long long a = 0; !cur_s.feasible && a < options.start_attempts; ++a) {
      if (a % kCheckEvery == 0 && time_up()) break;
      auto cand = propose(cur, allowed, rng);
      if (!cand) continue;
      Score s = eval(*cand);
      if (!s.feasible) s.violation = violation_measure(*cand, params, options.constraints);
      const double dv = s.feasible ? -1e300 : s.violation - cur_s.violation;
      if (dv <= 0.0 || rng.unit() < std::exp(-dv / kRepairTemperature)) {
        cur = std::move(*cand);
        cur_s = s;
      }
    }
    if (!cur_s.feasible) {
      res.hit_limit = sh.out_of_time.load();
      return;
    }
    auto improve_best = [&](const std::vector<ModuleSpec>& m, const Score& s) {
      if (res.found && s.merit <= res.score.merit) return;
      res.found = true;
      res.best = m;
      res.score = s;
      res.time_to_best = elapsed(sh);
      std::lock_guard<std::mutex> lock(sh.mutex);
      if (s.merit > sh.best_merit) {
        sh.best_merit = s.merit;
        sh.best_value = s.value;
        sh.has_best = true;
      }
    };
    improve_best(cur, cur_s);
    const long long per = std::max<long long>(1, options.iterations / options.restarts);
    bool stop = false;
    for (int r = 0; r < options.restarts && !stop; ++r) {
      if (r > 0) {
        cur = res.best;
        cur_s = res.score;
      }
      const double T0 = options.initial_temperature * std::max(std::abs(cur_s.merit), 1e-12);
      for (long long it = 0; it < per; ++it) {
        if (it % kCheckEvery == 0) {
          if (time_up()) {
            res.hit_limit = true;
            stop = true;
            break;
          }
          if (t == 0) report(false);
        }
        if (options.target > 0.0 && res.found &&
            (is_maximised(options.objective) ? res.score.value >= options.target : res.score.value <= options.target)) {
          stop = true;
          break;
        }
        const double temp = T0 * std::pow(options.final_temperature_ratio, static_cast<double>(it) / per);
        auto cand = propose(cur, allowed, rng);
        if (!cand) continue;
        const Score s = eval(*cand);
        if (!s.feasible) continue;
        const double delta = s.merit - cur_s.merit;
        if (delta >= 0.0 || rng.unit() < std::exp(delta / temp)) {
          cur = std::move(*cand);
          cur_s = s;
          improve_best(cur, cur_s);
        }
      }
    }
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
  if (best < 0) {
    out.status = any_limit ? SolveStatus::kLimit : SolveStatus::kInfeasible;
    out.message = any_limit ? "time limit reached before any valid configuration was found"
                            : "no valid configuration found (" + std::to_string(options.start_attempts) +
                                  " random starts per chain violate the constraints)";
    out.seconds = elapsed(sh);
    return out;
  }
  const auto& r = results[static_cast<std::size_t>(best)];
  // Deterministic polish: steepest ascent over every single move (rotor, spin, relocation) of the
  // best configuration, repeated while it improves (and time remains).
  std::vector<ModuleSpec> cur = r.best;
  Score cur_s = r.score;
  double ttb = r.time_to_best;
  for (bool improved = true; improved && !time_up();) {
    improved = false;
    std::vector<ModuleSpec> best_n;
    Score best_ns = cur_s;
    auto consider = [&](const std::vector<ModuleSpec>& m) {
      ++sh.evaluations;
      const Score s = score(m, params, options.objective, options.constraints, loose);
      if (s.feasible && s.merit > best_ns.merit * (1.0 + kPolishMinGain) + (best_ns.merit < 0 ? 0.0 : 0.0)) {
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
        std::set<LatticePoint> occ;
        for (std::size_t k = 0; k < n; ++k)
          if (k != i) occ.insert(cur[k].lattice);
        std::set<LatticePoint> frontier;
        for (const auto& q : occ)
          for (const auto& d : geometry::neighbour_offsets()) {
            const LatticePoint st = geometry::operator+(q, d);
            if (!occ.count(st) && st != cur[i].lattice) frontier.insert(st);
          }
        for (const auto& st : frontier) {
          auto mm = cur;
          mm[i].lattice = st;
          consider(mm);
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
  out.status = any_limit ? SolveStatus::kLimit : SolveStatus::kFeasible;
  out.message = any_limit ? "time limit reached; best configuration found returned" : "heuristic search finished";
  out.seconds = elapsed(sh);
  report(true);
  return out;
}

}  // namespace dodeca::optimize
