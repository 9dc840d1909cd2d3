#pragma once
/// @file Heuristic configuration search (beyond the paper): simulated annealing over valid
/// configurations, multi-threaded, seeded and reproducible.
///
/// Moves (each keeps the configuration a connected set of distinct lattice points):
///  - relocate: a module whose removal keeps the rest connected moves to a free lattice site
///    adjacent to the rest (with a rotor drawn from the allowed set);
///  - rotor: one module takes another allowed rotor direction;
///  - spin: one module's spin is flipped;
///  - swap: two modules exchange rotor and spin;
///  - branch shift: the part hanging at a module off one of its neighbours moves by a lattice
///    offset with its rotors (an arm grows, shrinks or turns in one step).
/// Each chain first cools `explore_starts` independent random starts briefly, then anneals with
/// `restarts` restarts from the best of them; every cooling ends with the steepest-ascent polish
/// of the final result (polish.hpp), so restarts go from local optima (an iterated local search).
/// Every candidate is scored exactly by `score` (constraints first; Program III.3 by the bracketing
/// Lawson iteration at `search_tolerance`), the best of each chain is re-scored at the tight
/// tolerance. The search runs `rounds` rounds (0: until the time limit) of `threads` chains on
/// std::threads, each chain with its own seed (chain.hpp chain_seed); later rounds restart chains
/// from earlier results (each continued at most once) or from fresh starts; the result is the
/// best over all (ties: the earlier round, then the lowest chain index). Same seed, threads, iterations and rounds ⇒ same result,
/// provided the time limit is not hit (then `status` is kLimit, the anytime search's normal end).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dodeca/cancel.hpp"
#include "dodeca/optimize/scoring.hpp"

namespace dodeca::optimize {

/// Progress of a running optimisation (search or MIP), reported from the calling thread or a
/// worker (the callback must be thread-safe).
struct Progress {
  double seconds = 0.0;
  double incumbent = 0.0;      ///< best objective value found so far (objective units)
  bool has_incumbent = false;
  double bound = 0.0;          ///< best proven bound (MIP), or NaN-free 0 with has_bound = false
  bool has_bound = false;
  double gap = 0.0;            ///< relative gap |bound − incumbent| / |incumbent| when both exist
  long long nodes = 0;         ///< MIP nodes, or candidates evaluated by the search
  double fraction_done = -1.0; ///< certify: animals finished / animals (−1: not reported)
  /// certify, while its first pass bounds the animals: the share bounded (−1: not in it).
  double first_pass_done = -1.0;
  std::string phase;           ///< "search", "mip", ...
};
using ProgressCallback = std::function<void(const Progress&)>;

/// The best configuration of a search so far, as the island exchange passes it between processes.
struct Incumbent {
  bool found = false;
  std::vector<ModuleSpec> best;
  double merit = 0.0;         ///< Score::merit of `best` at the chains' tolerance
  double time_to_best = 0.0;  ///< seconds at which `best` was found (by whichever island)
};
/// Called after every round with this island's incumbent and whether it wants to stop (time up,
/// target reached, cancelled); replaces the incumbent by the best over all islands and returns
/// true if any island wants to stop. Every island must call it the same number of times.
using IslandExchange = std::function<bool(Incumbent& incumbent, bool stop)>;

/// Options of the simulated-annealing search.
struct SearchOptions {
  int modules = 12;
  Objective objective = Objective::kTorque;
  Constraints constraints;
  ScoreOptions score;
  int threads = 1;
  unsigned long long seed = 1;
  /// Annealing iterations per chain and round (the reproducible budget).
  long long iterations = 200000;
  /// Rounds (the anytime search): each round runs `threads` chains of `iterations`; from round 1
  /// on, chain t of round r continues an earlier result when t + r is odd (re-heated restarts from
  /// the best result within 8 % of the incumbent not yet continued) and starts fresh otherwise;
  /// in the last round of a time limit every chain continues one. Every chain has its own seed.
  /// 0: rounds until `time_limit` (> 0 then), which is the normal end (status kLimit). Same seed,
  /// threads, iterations and rounds ⇒ same result.
  int rounds = 1;
  /// Island exchange after every round (multi-process search, dodeca-mpi); empty: none.
  IslandExchange exchange;
  /// Restarts per chain (each restart re-heats from the chain's best; iterations are split).
  int restarts = 48;
  /// Every cooling (each explored start, each restart) ends with the polish's steepest ascent over
  /// all single moves, and its local optimum is what the chain keeps and restarts from; skipped
  /// for a cooling of fewer iterations than one neighbourhood scan has candidates (large n).
  bool polish_coolings = true;
  /// Independent random starts per chain, each cooled once with an equal part of the first
  /// `explore_share` of `iterations` (skipped when a start is given, or when growing a valid
  /// start costs more candidates than its cooling would get, as for large n).
  int explore_starts = 16;
  double explore_share = 0.4;
  /// Initial temperature as a fraction of |merit| of the starting point, and final/initial ratio.
  double initial_temperature = 0.05;
  double final_temperature_ratio = 1e-4;
  /// Relative tolerance of the Lawson scorer inside the chains (the final best is re-scored with
  /// `score.minimax_tolerance`).
  double search_tolerance = 1e-3;
  /// Lawson iterations per candidate inside the chains. Lawson converges linearly and slowly for
  /// large n (thousands of iterations at n = 100); a candidate stopped here is ranked by its
  /// certified lower bound, which is conservative. The final best is re-scored with
  /// `score.minimax_max_iterations`.
  int search_lawson_iterations = 400;
  /// Wall-clock limit in seconds (0: none). Hitting it ends the chains early (status kLimit).
  double time_limit = 0.0;
  /// Requested cancellation ends the chains at their next time check; the best found so far is
  /// returned with status kInterrupted.
  CancelToken cancel;
  /// Stop a chain early when the target value is reached (objective units; 0: none).
  double target = 0.0;
  /// Starting configuration (optional); otherwise a random valid one is grown.
  std::optional<std::vector<ModuleSpec>> start;
  /// Attempts at growing a random valid start before declaring the request infeasible.
  int start_attempts = 20000;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Result of a search.
struct SearchResult {
  SolveStatus status = SolveStatus::kInfeasible;  ///< kFeasible (heuristic), kLimit, kInfeasible, kInterrupted
  std::string message;
  std::vector<ModuleSpec> best;  ///< empty if nothing feasible was found
  Score score;                   ///< exact score of `best`
  double seconds = 0.0;
  long long evaluations = 0;
  double time_to_best = 0.0;     ///< seconds at which the returned best was first found
  int rounds = 0;                ///< rounds run (the last may have been cut by the time limit)
};

/// Runs the search. @throws InputError for invalid options.
[[nodiscard]] SearchResult search(const SearchOptions& options, const ModuleParams& params = {},
                                  const ProgressCallback& progress = {});

/// A random connected set of `n` lattice points containing the origin, grown site by site from
/// the frontier (uniform over frontier sites), restricted to `max_layers` layers if > 0.
[[nodiscard]] std::vector<LatticePoint> random_animal(int n, unsigned long long seed, int max_layers = 0);

}  // namespace dodeca::optimize
