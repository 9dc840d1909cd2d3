#pragma once
/// @file One annealing chain of the search (search.hpp) and the state the chains of a search
/// share. Internal: used by src/optimize/ and its tests.

#include <atomic>
#include <chrono>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "dodeca/optimize/search.hpp"
#include "moves.hpp"

namespace dodeca::optimize::annealing {

using Clock = std::chrono::steady_clock;

/// What the chains of one search share: the options, the clock, the progress report and the best
/// value so far (guarded by `mutex`; the counters are atomic).
class SearchContext {
 public:
  SearchContext(const SearchOptions& options, const ModuleParams& params, const ProgressCallback& progress);
  const SearchOptions& options;
  const ModuleParams params;  ///< a copy: a context must not outlive a caller's temporary (ASan found one)
  std::vector<int> allowed;  ///< allowed rotors (default: upward_rotors())
  ScoreOptions loose;        ///< the scorer inside the chains (search_tolerance, search_lawson_iterations)
  bool maximise = true;      ///< the objective is maximised
  std::atomic<long long> evaluations{0};
  std::atomic<bool> out_of_time{false};
  /// Seconds since the search started.
  [[nodiscard]] double elapsed() const;
  /// True (and remembered) once the time limit has passed.
  bool time_up();
  /// Reports progress (at most every kProgressPeriod seconds unless `force`).
  void report(bool force);
  /// Records a chain's new best for the progress reports.
  void offer_best(const Score& s);

 private:
  const ProgressCallback progress_;  ///< a copy, for the same reason
  Clock::time_point start_;
  std::mutex mutex_;
  double last_report_ = -1.0;
  bool has_best_ = false;
  double best_value_ = 0.0;
  double best_merit_ = -std::numeric_limits<double>::infinity();
};

/// The outcome of one chain.
struct ChainResult {
  bool found = false;
  std::vector<ModuleSpec> best;
  Score score;
  double time_to_best = 0.0;
  bool hit_limit = false;
  std::string start_failure;  ///< why the least violating start of the repair walks was infeasible
};

/// The seed of chain `index` in round `round` (round 0: seed + index · the 64-bit golden ratio).
[[nodiscard]] unsigned long long chain_seed(unsigned long long seed, int index, int round);

/// One chain: a start grown at random (or given) and repaired, `explore_starts` independent starts
/// cooled briefly, then annealing with `restarts` restarts from the best. Chain t of round r draws
/// from chain_seed(seed, t, r), so its result depends only on the options, t, r and its start (as
/// long as the time limit is not hit).
class Chain {
 public:
  /// `start` (may be null): the chain's starting configuration, else options.start, else random.
  Chain(SearchContext& ctx, int index, ChainResult& result, unsigned long long seed,
        const std::vector<ModuleSpec>* start = nullptr);
  void run();

 private:
  /// The chain's current state; its Lawson weights warm-start the scoring of its neighbours.
  struct State {
    std::vector<ModuleSpec> cur;
    Score score;
    VectorX weights;
  };
  Score eval(const std::vector<ModuleSpec>& m, LawsonHint* hint, const KnownChecks& known = {});
  /// Counts `k` candidates rejected without scoring (they failed a check shared with others).
  void count_rejected(long long k);
  void improve_best(const std::vector<ModuleSpec>& state, const Score& sc);
  void note_violation(const Score& sc);
  bool repair(std::vector<ModuleSpec>& cur, Score& cur_s, long long attempts);
  std::optional<Move> repair_move(const std::vector<ModuleSpec>& cur, const std::vector<std::array<int, 2>>& wakes);
  std::vector<ModuleSpec> random_rotors(const std::vector<LatticePoint>& pts);
  State make_state(const std::vector<ModuleSpec>& m);
  void step(State& rp, double temp);
  void anneal(const std::vector<ModuleSpec>& start, long long iterations, int restarts);
  /// Polishes a cooling's end state (polish.hpp) and offers the result as the chain's best.
  void polish_end(const State& rp);
  bool grow_start(std::vector<ModuleSpec>& cur, Score& cur_s);
  long long explore(std::vector<ModuleSpec>& cur, Score& cur_s, long long start_cost);

  SearchContext& ctx_;
  const SearchOptions& o_;
  const std::vector<ModuleSpec>* start_;  ///< given start (this chain's or the options'), or null
  int t_;
  ChainResult& res_;
  Rng rng_;
  long long evaluations_ = 0;  ///< this chain's own count (deterministic, unlike the shared one)
  double least_violation_ = std::numeric_limits<double>::infinity();
};

}  // namespace dodeca::optimize::annealing
