#pragma once
/// @file Program III.3 (and III.2, Q = I) by a certified Lawson iteration: the default back-end of
/// `largest_sphere` / `largest_ellipse` and the solver of the configuration search's scoring.
///
/// In the reduced form of programs.hpp (C = D Kᵀ, P D = I_r, W = Kᵀ Q⁺ K) Program III.3 is the
/// group minimax  min_D max_j ‖d_j L‖ / margin_j  s.t. P D = I_r  (W = L Lᵀ). For weights v ≥ 0,
/// Σ v = 1, the weighted least-squares value √(Σ_j v_j e_j²) at its minimiser (closed form
/// D = V⁻¹Pᵀ(PV⁻¹Pᵀ)⁻¹ with V = diag(v_j / margin_j²), optimal for every PSD W) is a lower bound on
/// the optimal s*, and max_j e_j of that D an upper bound, so every iterate brackets the optimum
/// radius 1/s* between two certified values; Lawson's update v_j ← v_j e_j / Σ v_k e_k drives the
/// gap to zero. When n = rank the allocation is unique and the result is exact after one step.

#include "dodeca/allocation/problem.hpp"
#include "dodeca/types.hpp"

namespace dodeca::allocation {

/// Options of the Lawson iteration.
struct LawsonOptions {
  /// Stop when (upper − lower) ≤ tolerance · upper (relative gap of the certified bracket).
  double tolerance = 1e-10;
  int max_iterations = 20000;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Result of the Lawson iteration for Program III.3 at fixed configuration.
struct MinimaxResult {
  AllocationMatrix C;      ///< proper allocation matrix achieving `radius`
  double radius = 0.0;     ///< ellipse radius of C: a certified lower bound on the optimum 1/s*
  double upper = 0.0;      ///< certified upper bound on the optimum radius
  int iterations = 0;
  int qr_iterations = 0;   ///< of those, solved by the QR route (the rest by Cholesky, see lawson.cpp)
  bool converged = false;  ///< (upper − radius) ≤ tolerance · upper
  bool cut_off = false;    ///< stopped early: `upper` fell below LawsonHint::stop_below
  VectorX weights;         ///< final Lawson weights (a warm start for a neighbouring problem)
};

/// Warm start and early exit of the Lawson iteration, used by the configuration search where most
/// candidates are rejected: a neighbouring candidate's weights cut the iterations, and a candidate
/// whose certified upper bound drops below the acceptance threshold need not be solved further.
struct LawsonHint {
  VectorX weights;           ///< initial weights (size n, ≥ 0), or empty for uniform
  double stop_below = 0.0;   ///< stop as soon as the certified upper bound < this (0: never)
};

/// Program III.3 with ellipse matrix Q by the certified Lawson iteration (see the file comment).
/// @throws InputError if Q is not symmetric PSD (naming "Q") or the options are invalid.
[[nodiscard]] MinimaxResult minimax_ellipse(const PreparedProblem& p, const Matrix6& Q,
                                            const LawsonOptions& options = {}, const LawsonHint* hint = nullptr);

}  // namespace dodeca::allocation
