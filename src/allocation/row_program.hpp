#pragma once
/// @file (internal) The row-separable convex program shared by Programs III.3 and III.4:
///   minimise τ  s.t.  P D = I_r,  φ_j(d_j) − w_j τ ≤ 0  (j = 0 … n−1),
/// D (n × r) with rows d_j, P (r × n) full row rank, φ_j convex and twice differentiable.
/// The Ipopt back-end passes each inequality divided by w_j (φ_j/w_j − τ ≤ 0, the same set):
/// Ipopt's feasibility tolerance is absolute, and a module whose hover input is near a bound has
/// w_j ~ 1e-6 of the others, so unscaled rows let it exceed its margin and lose authority (a
/// 45-module vehicle came out 8e-4 below CSDP and the Lawson bracket).

#include <functional>
#include <string>

#include <Eigen/Dense>

#include "dodeca/allocation/programs.hpp"

namespace dodeca::allocation::detail {

/// φ_j at d (length r); writes the gradient (r) and, if `hess` is non-null, the Hessian
/// (r × r column-major) when those pointers are non-null.
using RowFunction = std::function<double(int j, const double* d, double* grad, double* hess)>;

struct RowProgram {
  Eigen::MatrixXd P;   ///< r × n
  Eigen::MatrixXd D0;  ///< n × r starting point, P D0 = I
  Eigen::VectorXd w;   ///< n positive weights
  RowFunction phi;
  bool quadratic = false;  ///< φ_j quadratic: constant Hessians (lets Ipopt skip re-evaluation)
};

struct RowSolution {
  Eigen::MatrixXd D;
  double tau = 0.0;
  SolveStatus status = SolveStatus::kFailure;
  std::string solver_status;
  std::string message;
  int iterations = 0;
  double seconds = 0.0;
  double dual_infeasibility = 0.0;
};

/// Copies a solver's outcome (status, its own status text, message, time, iterations and the
/// relative duality gap) into a program result.
template <class Result>
void copy_outcome(const RowSolution& sol, Result& res) {
  res.status = sol.status;
  res.solver_status = sol.solver_status;
  res.message = sol.message;
  res.seconds = sol.seconds;
  res.iterations = sol.iterations;
  res.gap = sol.dual_infeasibility;
}

/// Solves a RowProgram with Ipopt (exact derivatives). Never prints.
RowSolution solve_ipopt(const RowProgram& prog, const ProgramOptions& options);

/// Moves D onto P D = I by the minimum-norm correction D += P⁺ (I − P D).
void project_onto_equalities(const Eigen::MatrixXd& P, Eigen::MatrixXd& D);

/// Minimum-norm solution D0 = Pᵀ (P Pᵀ)⁻¹ of P D = I.
Eigen::MatrixXd min_norm_solution(const Eigen::MatrixXd& P);

}  // namespace dodeca::allocation::detail
