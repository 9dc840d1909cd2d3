#pragma once
/// @file A bound of Program III.3 that sees its linear allocation, for a node of the branch and
/// bound whose modules each have a set of candidate columns (certify.hpp).
///
/// Program III.3 with the ball in the subspace S (torque or thrust coordinates, E the 6 × 3 matrix of
/// their unit vectors) asks for a linear allocation C with M_tt C = H; at 6 DOF H = I, so the rows
/// x_i ∈ R³ of C's S columns satisfy Σ_i m_i x_iᵀ = E, and the radius r satisfies r ‖x_i‖ ≤ δ_i with
/// δ_i = min(u_max − u^h_i, u^h_i − u_min). For every 6 × 3 matrix D with tr(Eᵀ D) = 1,
///     1 = tr(Eᵀ D) = Σ_i ⟨Dᵀ m_i, x_i⟩ ≤ Σ_i ‖Dᵀ m_i‖ δ_i / r,   so   r ≤ Σ_i δ_i ‖Dᵀ m_i‖,
/// with equality for the best D (the two are an SOCP and its dual). The hover input only satisfies
/// M_tt u^h = t^h: for every ν ∈ R⁶,
///     Σ_i δ_i(u^h_i) g_i = ⟨ν, t^h⟩ + Σ_i [g_i δ(u^h_i) − u^h_i ⟨ν, m_i⟩] ≤ ⟨ν, t^h⟩ + Σ_i φ(g_i, ⟨ν, m_i⟩),
///     φ(g, a) = max over u ∈ [u_min, u_max] of g δ(u) − u a = max(−u_min a, −u_max a, g h − ū a)
/// (g = ‖Dᵀ m‖ ≥ 0, h = (u_max − u_min)/2, ū = (u_max + u_min)/2: the concave δ peaks at ū). So every
/// pair (D, ν) — an *allocation row* — bounds every candidate by one term per module again, and a
/// module whose choice is open contributes the largest of its choices' terms. Where the support-
/// function bound lets an open module turn its rotor towards each direction separately, this one
/// makes it serve all of S at once through one allocation row, as a linear allocation must; it
/// contains that bound (D = d wᵀ, ν = −d gives h_A(d) − ⟨d, t^h⟩), and at a complete candidate its
/// minimum over (D, ν) is the best Program III.3 radius over every hover input, which is the value
/// when n = rank (u^h is then unique).
///
/// The minimum over (D, ν) is a convex nonsmooth program in 24 variables; it is approached by
/// L-BFGS (NLopt) on a log-sum-exp smoothing at decreasing temperatures, within a fixed budget of
/// evaluations, and every row it returns is evaluated exactly, so the bound holds however far the
/// optimiser got. The budget trades tightness for time: on complete 6-module candidates the row
/// ends 0–5 % above the value (the directions' bound is the value there), and the certification
/// uses rows where they beat the directions by far, at the roots and above rank.

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "dodeca/config/module_params.hpp"
#include "dodeca/types.hpp"

namespace dodeca::optimize::detail {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// One allocation row (D, ν) of the file comment; D's S block has trace 1.
struct AllocationRow {
  Eigen::Matrix<double, 6, 3> D = Eigen::Matrix<double, 6, 3>::Zero();
  Vector6d nu = Vector6d::Zero();
};

/// The variables the optimisers move: Z (6 × 3, column-major) then ν, 24 numbers.
inline constexpr int kAllocationRowVariables = 24;
/// The row of variables x: D = Z + (1 − tr Z_S)/3 · E, so that tr D_S = 1 for every x; x = 0 gives
/// D = E/3, ν = 0, the optimisers' start.
[[nodiscard]] AllocationRow allocation_row_from(const double* x, int subspace_offset);

/// The input box and hover wrench the rows are evaluated with.
struct AllocationBoxes {
  int subspace_offset = 3;  ///< 3: torque (rows 3..5 of the wrench), 0: thrust
  Wrench t_h = Wrench::Zero();
  double u_min = 0.0, u_max = 1.0;
};

/// φ(‖Dᵀ m‖, ⟨ν, m⟩): the term of one choice with column m.
[[nodiscard]] double allocation_term(const AllocationRow& row, const Vector6d& m, const AllocationBoxes& box);

/// ⟨ν, t^h⟩ plus what the hover residual of the scoring (tol::kLpFeasibility relative) can add.
[[nodiscard]] double allocation_constant(const AllocationRow& row, const AllocationBoxes& box);

/// A row and its bound: constant + Σ_i max over module i's columns of their terms (not inflated).
struct AllocationRowResult {
  AllocationRow row;
  double bound = 0.0;
};

/// Objective evaluations of one row's minimisation (each one pass over every candidate column):
/// an animal's root (some 140 columns at 7 modules, 2 × 10⁵ of them in a first pass) gets the
/// default, a node with its rotors fixed (2 columns per module) four times as many.
inline constexpr int kAllocationRowEvaluations = 180;
inline constexpr int kAllocationNodeRowEvaluations = 4 * kAllocationRowEvaluations;

/// The row of the file comment, minimised approximately over (D, ν) with about `evaluations`
/// evaluations, for modules whose candidate columns are `columns[i]` (none may be empty), from
/// `start` (else D = E/3, ν = 0). Stops early once the bound is at or below `cut`. Nothing when the
/// optimiser produced no finite row.
[[nodiscard]] std::optional<AllocationRowResult> best_allocation_row(const std::vector<std::vector<Vector6d>>& columns,
                                                                     const AllocationBoxes& box,
                                                                     const AllocationRow* start = nullptr,
                                                                     double cut = -1e300,
                                                                     int evaluations = kAllocationRowEvaluations);

}  // namespace dodeca::optimize::detail
