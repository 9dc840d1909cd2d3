#pragma once
/// @file Certified optima of small vehicles by a combinatorial branch and bound over lattice
/// animals and rotor choices, every complete candidate scored exactly by `score` (the certified
/// Lawson solver of Program III.3) and every partial one cut off by a bound on all its completions.
///
/// The bound. Program III.3's ball (centre t^h, radius r in the objective's subspace S, torque or
/// thrust coordinates) is reached by u = u^h + C w inside the input box, so every point t^h + w of
/// it lies in the attainable set A = {M_tt u : u ∈ [u_min, u_max]ⁿ}. A is a zonotope with support
/// function h_A(d) = Σ_i max(u_min⟨d, m_i⟩, u_max⟨d, m_i⟩) (m_i the columns of M_tt), so for every
/// direction d ∈ R⁶
///     r ≤ G(d) / ‖S d‖,   G(d) = h_A(d) − ⟨d, t^h⟩,
/// and the terms of h_A are one per module. A module whose rotor and spin are still open contributes
/// the largest of its candidate terms, which bounds every completion. With the positions of an
/// animal fixed (the centre of mass with them) the columns of each module's choices are known, the
/// wake exclusion (eq. 38) removes choices module by module, and the bound of a node is the minimum
/// of these sums over a set of directions d. The directions come from small LPs (Clp): for a unit
/// w ∈ S, min_d G(d) subject to ⟨d, w⟩ = 1 is the LP dual of "the largest r with t^h + r w attainable
/// when each open module may split its input over all its choices". When n = rank the allocation is
/// unique and the bound of a complete candidate equals its value (the LP minimisers are facet
/// normals of the parallelotope A, the nearest facet among them), so the bound is tight at the
/// leaves and loose only through the open modules. Near the root a second LP tightens it: one
/// mixture of each open module's choices for all directions at once (`mix_depth`). At 6 DOF the
/// table also holds allocation rows (src/optimize/allocation_bound.hpp): bounds of the same
/// one-term-per-module form that see Program III.3's linear allocation, which the zonotope does not
/// when n > rank — one per animal's root and, from `spin_node_rows_from` modules, one per node whose
/// rotors are all fixed, which also screens that node's leaves before `score`.
///
/// Animals are taken one per 120°-rotation orbit when that is exact (enumerate.hpp), ordered by
/// their root bound, best first; the search stops when the best remaining root bound is no larger
/// than the incumbent (relative tolerance `relative_gap`). Status optimal then means: no candidate
/// of `modules` modules satisfying the constraints scores more than `bound`, with
/// (bound − value) ≤ relative_gap · bound.
///
/// Several processes can share one run (CertifyOptions::peers, certify_peers.hpp): each bounds and
/// explores its share of the animals, incumbent values pass between them as they go, and the end
/// reduces bound, counters and best candidate, so that every process returns the same proof.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dodeca/cancel.hpp"
#include "dodeca/optimize/certify_checkpoint.hpp"
#include "dodeca/optimize/certify_peers.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/optimize/search.hpp"
#include "dodeca/status.hpp"

namespace dodeca::optimize {

/// Relative optimality gap at which the branch and bound declares a candidate optimal.
inline constexpr double kCertifyRelativeGap = 1e-6;
/// Relative inflation of every computed bound, covering floating-point rounding in its sums (about
/// 30 terms of size ≤ 10²: rounding ≤ 1e-13 relative), so that pruning is never wrong by rounding.
inline constexpr double kBoundRounding = 1e-9;
/// Default number of subspace directions w whose LPs give each animal's bound directions.
inline constexpr int kCertifyDirections = 32;
/// Default number of directions of the first pass over all animals (ordering and first cut).
inline constexpr int kCertifyScreenDirections = 12;
/// Largest number of modules whose animals the branch and bound enumerates (2.3 million rotation
/// orbits at 8, 27 million at 9). Above it every animal is bounded by the all-animals bound
/// (the points of a connected animal lie within (n − 1)/2 neighbour distances of its centre of
/// mass, their distances from it sum to at most (n² − 1)/3 of them), which is loose: status limit.
inline constexpr int kCertifyEnumeratedModules = 8;
/// Seconds between two checkpoints of a run: a kill loses at most this much work.
inline constexpr double kCertifyCheckpointInterval = 60.0;

struct CertifyOptions {
  int modules = 6;
  Objective objective = Objective::kTorque;  ///< torque or thrust (the ball of Program V.1)
  Constraints constraints;
  ScoreOptions score;
  double relative_gap = kCertifyRelativeGap;
  double time_limit = 600.0;                 ///< seconds; status limit with the proven bound when reached
  /// A known candidate (e.g. the search's best): the first incumbent, so that pruning starts at once.
  std::optional<std::vector<ModuleSpec>> start;
  int directions = kCertifyDirections;       ///< w directions per animal (Fibonacci sphere of S)
  /// Directions of the first pass that bounds every animal to order them (at most `directions`).
  int screen_directions = kCertifyScreenDirections;
  /// Nodes up to this depth (rotors fixed) are also bounded by the LP of one choice mixture for
  /// all directions (one LP per node; at 6 modules depth 2 lowered the bound faster than 4).
  int mix_depth = 2;
  /// At 6 DOF, bound each animal's root also by an allocation row (Program III.3's linear allocation
  /// serving all of S at once; src/optimize/allocation_bound.hpp), found by L-BFGS in about a
  /// millisecond: much tighter than the directions when n > rank, where their zonotope's inscribed
  /// ball exceeds what a linear allocation reaches.
  bool allocation_rows = true;
  /// With allocation_rows, from this many modules each node with every rotor fixed (its spins open)
  /// gets its own row too, which then screens its leaves before `score`: above rank the animal's
  /// rows are loose at the leaves, and a row costs less than a few of the 2ⁿ scores it saves.
  int spin_node_rows_from = 7;
  int threads = 1;  ///< animals are explored by this many threads (one incumbent, shared)
  CancelToken cancel;
  /// Saves the state (certify_checkpoint.hpp) to this file every `checkpoint_interval` seconds of
  /// the second pass and when the run ends, however it ends after the first pass (empty: never).
  std::string checkpoint;
  double checkpoint_interval = kCertifyCheckpointInterval;
  /// Continues the certification that wrote it: its finished animals are not explored again and
  /// its incumbent is the first one. Its fingerprint must be this run's.
  std::optional<CertifyCheckpoint> resume;
  /// Other processes sharing this certification (certify_peers.hpp); null or size 1: this process
  /// alone. With more than one rank neither `checkpoint` nor `resume` may be given.
  std::shared_ptr<CertifyPeers> peers;
  [[nodiscard]] std::string validate() const;
};

struct CertifyResult {
  SolveStatus status = SolveStatus::kFailure;  ///< optimal | limit | interrupted | infeasible
  std::string message;
  bool found = false;
  std::vector<ModuleSpec> best;
  Score score;
  double bound = 0.0;          ///< proven upper bound of the objective over every candidate
  double gap = 0.0;            ///< (bound − value) / bound
  bool start_used = false;     ///< the start was feasible and became the first incumbent
  long long animals = 0;       ///< animals (one per rotation orbit when rotation_reduced)
  bool rotation_reduced = false;
  long long animals_pruned = 0;  ///< animals cut off by a root bound, unable to hover, or without a choice
  /// The counters (animals_pruned, nodes, leaves, quick_leaves, lp_solves, allocation_rows,
  /// allocation_row_cuts) are summed over the ranks
  /// when `peers` share the run: the whole proof's, as in one process.
  long long nodes = 0;         ///< partial assignments whose bound was computed
  long long leaves = 0;        ///< complete candidates scored by `score`
  long long quick_leaves = 0;  ///< complete 6 × 6 candidates screened by their closed-form value
  long long lp_solves = 0;
  long long allocation_rows = 0;      ///< allocation rows optimised (roots and spin nodes)
  long long allocation_row_cuts = 0;  ///< spin nodes and leaves cut off by their allocation row
  int ranks = 1;               ///< processes that shared the run (peers)
  /// Per rank (ranks entries): its nodes, and the animals its second pass explored (not cut off by
  /// their root bound).
  std::vector<long long> nodes_per_rank, animals_explored_per_rank;
  double seconds = 0.0;
  double first_pass_seconds = 0.0;  ///< of `seconds`, the first pass (with its gather over ranks)
  double time_to_best = 0.0;
  long long animals_resumed = 0;  ///< animals the resumed checkpoint had finished
  double seconds_before = 0.0;    ///< time the runs before this one spent (resume)
  bool checkpoint_written = false;
  /// The bound is (or includes) the all-animals bound: more modules than kCertifyEnumeratedModules,
  /// or stopped before the first pass had bounded every animal.
  bool bound_over_all_animals = false;
  /// The bound over time: one point per progress interval (1 s) in which the incumbent or the bound
  /// changed, and the final one.
  struct HistoryPoint {
    double seconds = 0.0, incumbent = 0.0, bound = 0.0, fraction_done = 0.0;
    bool has_incumbent = false, has_bound = false;
  };
  std::vector<HistoryPoint> bound_history;
};

/// Runs the branch and bound (up to kCertifyEnumeratedModules modules; above it, only the bound).
/// @throws InputError for invalid options (an objective other than torque or thrust, modules < 1). Returns status infeasible when no candidate satisfies
/// the constraints (proven), limit / interrupted with the bound proven so far.
[[nodiscard]] CertifyResult certify(const CertifyOptions& options, const ModuleParams& params = {},
                                    const ProgressCallback& progress = {});

/// The bound of the file comment for one complete candidate (positions and rotors as given, no
/// constraint checked): min over the directions' LP minimisers of G(d)/‖S d‖, an upper bound of its
/// Program III.3 value, equal to it when n = rank; −∞ when t^h is not attainable at all.
/// @throws InputError for an objective other than torque or thrust, or a rotor index outside H.
[[nodiscard]] double candidate_bound(const std::vector<ModuleSpec>& modules, const ModuleParams& params,
                                     Objective objective, int directions = kCertifyDirections);

}  // namespace dodeca::optimize
