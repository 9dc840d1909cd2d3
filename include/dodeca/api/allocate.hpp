#pragma once
/// @file Capability "allocate": a proper control-allocation matrix C by one of the four methods of
/// Section III.B (pinv = Fact III.2, sphere = Program III.2, ellipse = Program III.3 with Q_s,
/// power = Program III.4), the authority it leaves, the exact global authority of T, rotor
/// failures and the data of Figs. 8–10.

#include <nlohmann/json.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dodeca/allocation/allocate.hpp"
#include "dodeca/allocation/failures.hpp"
#include "dodeca/allocation/zonotope.hpp"
#include "dodeca/api/schema.hpp"
#include "dodeca/cancel.hpp"
#include "dodeca/config/configuration.hpp"

namespace dodeca::api {

struct AllocateRequest {
  std::string method = "sphere";        ///< pinv | sphere | ellipse | power
  double s = 1.0;                       ///< Q_s = diag(I/s, s I) of the ellipse method
  std::string solver = "lawson";        ///< back-end of Programs III.2–III.4 (allocation::backend_from_string)
  int max_iterations = 1000;            ///< iteration limit of Ipopt (CSDP keeps its built-in limit)
  int lawson_max_iterations = 5000;     ///< iteration limit of the Lawson iteration (then Ipopt takes over)
  std::optional<VectorX> hover_input;   ///< u^h (n values, M_tt u^h = t^h); default M_tt⁺ t^h
  std::optional<Matrix6> sigma;         ///< command covariance Σ of eq. (12); default default_command_covariance
  bool global_authority = true;         ///< also the exact authority of the reachable set T (zonotope)
  double global_max_seconds = 0.0;      ///< time budget of the global authority (0 = none; see ZonotopeOptions)
  std::function<void(std::uint64_t, std::uint64_t)> global_progress;  ///< its progress callback, or empty
  /// Requested (Ctrl-C): the global authority stops with its certified bracket and the report
  /// carries "interrupted": true (failures and sweep are then skipped).
  CancelToken cancel;
  bool failures = false;                ///< every single rotor failure (and pair when n ≥ 8)
  std::string sweep_dir;                ///< non-empty: write the data and pictures of Figs. 8–10 here
  int sweep_points = 41;                ///< s values of the sweep
};

/// The computation options of AllocateRequest: method, s, solver, hover_input, sigma,
/// max_iterations (alias max_iter), lawson_max_iterations (alias lawson_max_iter),
/// global_authority, global_max_seconds (alias global_seconds), failures, sweep_points. The sweep's
/// folder is a front end's own output option (sweep_dir).
[[nodiscard]] const Schema<AllocateRequest>& allocate_schema();

struct AllocateReport {
  std::string name;
  AllocateRequest request;
  allocation::PreparedProblem problem;
  allocation::AllocationSummary summary;
  std::optional<allocation::GlobalAuthority> global;  ///< when requested
  std::vector<allocation::FailureCase> failures;      ///< when requested
  std::vector<std::string> sweep_files;               ///< written into request.sweep_dir
};

/// Runs the request on `c`.
/// @throws InputError for bad options (method, s, solver, sizes of hover_input / sigma — the
/// message names the option); InfeasibleError if the vehicle cannot hover or the program is
/// infeasible; SolverError (with the solver's own status) on a solver failure or limit.
[[nodiscard]] AllocateReport allocate(const Configuration& c, const AllocateRequest& request);

/// The `dodeca allocate --json` object: name, method, dof, allocation_matrix (n × 6), projector,
/// hover_input, radius, authority {thrust_3d, torque_3d, fx … tz}, max_avg_power, solver {name,
/// status, solver_status, seconds, iterations, gap}, fact_iii1, sigma, units, s (ellipse),
/// global_authority, authority_ratio, failures, sweep.
[[nodiscard]] nlohmann::json to_json(const AllocateReport& r);

/// {thrust_3d, torque_3d, fx, fy, fz, tx, ty, tz} of an authority (null where not finite).
[[nodiscard]] nlohmann::json authority_json(const allocation::Authority& a);

/// The 6 × 6 Σ of a list: 6 variances (diagonal) or 36 entries row-major.
/// @throws InputError naming `--sigma` otherwise.
[[nodiscard]] Matrix6 sigma_from_list(const std::vector<double>& v);

}  // namespace dodeca::api
