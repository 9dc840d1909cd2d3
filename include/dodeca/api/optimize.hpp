#pragma once
/// @file Capability "optimize": the best configuration of N modules for a job (Section V) by the
/// heuristic search, by the mixed-integer model of Program V.1 (warm-started by the search, with
/// the C3v-symmetric sampler as a fallback) or by the certified branch and bound of small vehicles
/// (certify.hpp), every result re-checked outside the model by the allocation / structure libraries.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dodeca/api/schema.hpp"
#include "dodeca/cancel.hpp"
#include "dodeca/optimize/certify.hpp"
#include "dodeca/optimize/mip.hpp"
#include "dodeca/optimize/search.hpp"

namespace dodeca::api {

/// Relative agreement required between the reported value and the re-check (Ipopt at its default
/// tolerance vs the Lawson bracket at 1e-10): Ipopt's interior point stops about 1e-6 short of the
/// optimum at n = 100 (measured 1.1e-6).
inline constexpr double kRecheckRelative = 1e-5;
/// Default share of the time limit spent in the search that warm-starts the MIP.
inline constexpr double kWarmStartShare = 0.25;
/// Least time given to the symmetric-start sampler when the search used up the warm-start share.
inline constexpr double kMinSymmetricSeconds = 2.0;

struct OptimizeRequest {
  int modules = 12;
  int dof = 6;                          ///< required rank of M_tt: 4, 5 or 6
  std::string objective = "torque";     ///< torque | thrust | ellipse | sigma1 | sigma2 | power
  std::string method = "search";        ///< search | mip | certify
  double time_limit = 60.0;             ///< seconds, the whole run (warm start included)
  int threads = 2;
  std::uint64_t seed = 1;
  long long iterations = 200000;        ///< annealing iterations per thread and round
  int rounds = 1;                       ///< search rounds (0: until time_limit; the schema's rule when not given)
  std::vector<optimize::MinAuthority> min_authority;
  int layers = 0;                       ///< at most this many layers (0: no limit)
  bool wake = true;                     ///< wake exclusion (eq. 38)
  std::string hover = "min-norm";       ///< min-norm | uniform (CLI: --hover, or its older spelling --hover-input)
  double s = 1.0;                       ///< s of the ellipse objective
  int graph_radius = 1;                 ///< MIP sites G_k
  long long node_limit = 0;             ///< MIP: Cbc stops after this many nodes (0: none)
  long long start_samples = 0;          ///< MIP: the C3v start sampler stops after this many samples (0: time only)
  int root_cut_passes = 400;            ///< MIP: passes of the root cut loop before Cbc (0: off)
  double warm_start = -1.0;             ///< MIP, certify: seconds of search first (−1: kWarmStartShare of the limit, 0: off)
  double max_hover_deflection = 0.0;    ///< λ of eqs. (40)–(44), metres (0: off)
  std::string checkpoint;               ///< certify: save the state to this file (empty: never)
  double checkpoint_interval = optimize::kCertifyCheckpointInterval;  ///< certify: seconds between checkpoints
  std::string resume;                   ///< certify: continue the certification saved in this file
  std::optional<std::vector<ModuleSpec>> start;  ///< a starting configuration (search and MIP)
  ModuleParams params;                  ///< module parameters of the candidates
  CancelToken cancel;                   ///< request() ends the run with the best so far (status interrupted)
  /// Multi-process search (dodeca-mpi): this process's island index (its chains draw from seed +
  /// island) and the exchange of incumbents after every round (search.hpp); none by default.
  int island = 0;
  optimize::IslandExchange exchange;
  /// Multi-process certify (dodeca-mpi): the processes sharing the branch and bound
  /// (certify_peers.hpp); null by default. Its warm-start search uses `exchange` as islands.
  std::shared_ptr<optimize::CertifyPeers> certify_peers;
};

/// The independent re-check of the returned configuration.
struct Recheck {
  optimize::Verification verification;
  bool agrees = false;  ///< valid, DOF as required, value within kRecheckRelative
};

struct OptimizeReport {
  OptimizeRequest request;
  SolveStatus status = SolveStatus::kFailure;  ///< optimal | feasible | limit | interrupted
  std::string message;
  std::vector<ModuleSpec> best;                ///< empty only when interrupted before anything was found
  std::optional<Configuration> config;         ///< `best` as a configuration
  optimize::Score score;
  double bound = 0.0, gap = 0.0;               ///< NaN when no bound is known (the search)
  double seconds = 0.0;
  double hover_deflection = 0.0;               ///< recomputed ‖K⁺c‖ (m) with max_hover_deflection, else NaN
  Recheck recheck;
  nlohmann::json extra = nlohmann::json::object();  ///< method-specific keys of the JSON object
};

/// Every computation option of `optimize` (CLI, Python, HTTP). Its finish step applies the rule
/// of rounds_or_default() when `rounds` is not given. The starting configuration, module
/// parameters, cancel token and islands are each front end's own.
[[nodiscard]] const Schema<OptimizeRequest>& optimize_schema();

/// "AXIS=VALUE" (axis thrust_3d, torque_3d, fx … tz; value ≥ 0 in N or N m).
/// @throws InputError naming `--min-authority`.
[[nodiscard]] optimize::MinAuthority parse_min_authority(const std::string& kv);

/// The search rounds of a run whose caller may leave `rounds` and `iterations` unset — the rule of
/// every front end (optimize_schema()): `rounds` if given, else 1 when `iterations` was given (a
/// reproducible run), else 0 (the anytime search: rounds until the time limit).
[[nodiscard]] inline int rounds_or_default(std::optional<int> rounds, bool iterations_given) {
  return rounds ? *rounds : (iterations_given ? 1 : 0);
}

/// Runs the request. `progress` is called from the running thread(s) with incumbents and bounds.
/// @throws InputError for bad options (naming the option); InfeasibleError when the request is
/// proven infeasible (or the search finds nothing feasible); SolverError when the run ends with
/// nothing found for another reason. An interrupted run returns normally (status interrupted),
/// with `best` empty if nothing was found yet.
[[nodiscard]] OptimizeReport optimize(const OptimizeRequest& request, const optimize::ProgressCallback& progress = {});

/// One progress report as the CLI's progress line has it: {phase, seconds, incumbent, bound,
/// gap} (null when not known yet) plus `nodes` for the MIP or `evaluations` for the search.
[[nodiscard]] nlohmann::json progress_json(const optimize::Progress& p);

/// The `dodeca optimize --json` object: objective, method, value, status, bound, gap, seconds,
/// modules, dof, message, config (file format), recheck, plus the method's own keys (evaluations,
/// time_to_best_s, nodes, warm_start, hover_deflection_m, ...).
[[nodiscard]] nlohmann::json to_json(const OptimizeReport& r);

}  // namespace dodeca::api
