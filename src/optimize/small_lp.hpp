#pragma once
/// @file A dense two-phase primal simplex for the small LPs of the certified branch and bound
/// (a few rows, a few hundred columns): min cᵀx subject to A x = b, x ≥ 0. Internal.
///
/// Clp spends most of a solve of such an LP in its per-call set-up; a dense tableau of
/// (rows + 1) × (columns + rows + 1) entries pivots in microseconds. Dantzig's rule picks the
/// entering column, the ratio test breaks ties by the smallest basic index, and an iteration cap
/// ends a solve that would cycle (status kFailed: the caller then asks Clp). The callers use only
/// what they check themselves (a direction evaluated exactly, a Farkas ray verified), so the
/// solver's accuracy never decides a bound.

#include <Eigen/Dense>

namespace dodeca::optimize::detail {

struct SmallLpResult {
  enum class Status { kOptimal, kInfeasible, kUnbounded, kFailed };
  Status status = Status::kFailed;
  Eigen::VectorXd x;   ///< the optimal point (kOptimal)
  /// kOptimal: the duals y (Aᵀy ≤ c, bᵀy = cᵀx); kInfeasible: a Farkas ray (Aᵀy ≤ 0, bᵀy > 0).
  Eigen::VectorXd y;
  int iterations = 0;
};

/// Solves min cᵀx, A x = b, x ≥ 0 (A dense, m × N) within `max_iterations` pivots over both phases.
[[nodiscard]] SmallLpResult solve_small_lp(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c,
                                           int max_iterations);

}  // namespace dodeca::optimize::detail
