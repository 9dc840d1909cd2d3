#pragma once
/// @file The data every allocation program of Section III works on, validated once.
///
/// Convention used throughout the allocation module: a command t is allocated as
///   u = u^h + C (t − t^h),
/// so that t = t^h gives the hover input u^h exactly, whatever the proper matrix C (Programs III.2
/// and III.3 write the box as A (u^h + C t) ≤ b with t the deviation from hover; eq. (15) assumes
/// C t^h = u^h, which this convention makes true by construction).

#include <optional>
#include <string>

#include "dodeca/config/configuration.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"
#include "dodeca/types.hpp"

namespace dodeca::allocation {

/// Relative asymmetry ‖Q − Qᵀ‖_max / ‖Q‖_max accepted for the matrices Q (Program III.3) and Σ (eq. 12).
inline constexpr double kSymmetryRelative = 1e-10;
/// Most negative eigenvalue accepted (relative to the largest) before Q or Σ is declared not PSD.
inline constexpr double kPsdRelative = 1e-10;

/// Raw input of the allocation programs.
struct AllocationProblem {
  ActuationMatrix M_tt;              ///< 6 × n actuation matrix (Definition III.1)
  Wrench t_h = Wrench::Zero();       ///< hover actuation vector (eq. 10)
  double u_min = 0.0;                ///< lower input bound (eq. 1)
  double u_max = 1.0;                ///< upper input bound (eq. 1)
  std::optional<VectorX> u_h;        ///< hover input; default M_tt⁺ t^h (Section III.B.2)
};

/// Builds the problem of a configuration: M_tt, t^h (eq. 10), the module's u bounds.
[[nodiscard]] AllocationProblem make_problem(const Configuration& config,
                                             std::optional<VectorX> u_h = std::nullopt);

/// A validated problem with the derived quantities of Section III.
///
/// Invariants: K is 6 × rank with orthonormal columns spanning range(M_tt), H = K Kᵀ,
/// M_tt u_h = t_h to tol::kLpFeasibility (relative), u_min < u_h < u_max componentwise, and
/// margin(j) = min(u_max − u_h(j), u_h(j) − u_min) > tol::kHoverMargin (u_max − u_min): the
/// distance of module j's hover input to
/// the nearer bound, i.e. b_i − A_i u^h of Program III.2 for the binding one of its two rows.
struct PreparedProblem {
  ActuationMatrix M_tt;
  Wrench t_h = Wrench::Zero();
  double u_min = 0.0;
  double u_max = 1.0;
  VectorX u_h;
  VectorX margin;
  Eigen::Matrix<double, 6, Eigen::Dynamic> K;
  Matrix6 H = Matrix6::Zero();
  int rank = 0;
  double sigma_max = 0.0;  ///< largest singular value of M_tt, or √tr(M_tt M_ttᵀ) ≤ √6 of it (RangeBasis); scales the programs
  /// (Kᵀ M_tt M_ttᵀ K)⁻¹ when prepare has it (RangeBasis::kAnyWhenFullRank with K = I), else 0 × 0:
  /// the Lawson iteration's projection onto P D = I needs it, and would factor it again.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> range_gram_inverse;
  [[nodiscard]] int n() const noexcept { return static_cast<int>(M_tt.cols()); }
};

/// Which orthonormal basis K of range(M_tt) prepare() gives.
enum class RangeBasis {
  /// The left singular vectors of M_tt (descending), sigma_max exact.
  kSingularVectors,
  /// K = I when dynamics::full_rank_gram proves rank 6, sigma_max then its bound √tr(M_tt M_ttᵀ);
  /// otherwise kSingularVectors. Every program's result is the same in any basis (they work in
  /// range coordinates Kᵀ t); the search prepares each candidate this way, at a fifth of the cost.
  kAnyWhenFullRank,
};

/// Why try_prepare could not prepare a problem: the exception prepare() throws, as a value.
struct PrepareError {
  bool infeasible = false;  ///< true: InfeasibleError (cannot hover), false: InputError
  std::string message;
};

/// prepare() reporting a failure as a value: the search prepares every candidate, and many cannot
/// hover (an exception each cost it about 4 % of its time). `out` is unspecified on failure.
[[nodiscard]] std::optional<PrepareError> try_prepare(const AllocationProblem& problem, PreparedProblem& out,
                                                      RangeBasis basis = RangeBasis::kSingularVectors);

/// Validates and derives. @throws InputError for malformed data (sizes, non-finite entries,
/// u_min ≥ u_max, a given u_h with M_tt u_h ≠ t_h or outside the box — the message names
/// `hover_input[j]`); @throws InfeasibleError if t^h ∉ range(M_tt) or the default
/// u_h = M_tt⁺ t^h is on or outside the box (the message says which module and suggests
/// --hover-input).
[[nodiscard]] PreparedProblem prepare(const AllocationProblem& problem, RangeBasis basis = RangeBasis::kSingularVectors);

/// The margin a hover input must exceed to be strictly inside [u_min, u_max]:
/// tol::kHoverMargin of the range (the test of `prepare`).
[[nodiscard]] inline double min_hover_margin(double u_min, double u_max) noexcept {
  return tol::kHoverMargin * (u_max - u_min);
}

/// Result of centred_hover_input.
struct CentredHover {
  VectorX u;                  ///< hover input with M_tt u = t^h (empty if the LP failed)
  double margin = -1.0;       ///< min_j min(u_max − u_j, u_j − u_min); > 0 iff strictly inside the box
  SolveStatus status = SolveStatus::kFailure;
};
/// Ipopt `tol` of the centred-hover LP.
inline constexpr double kCentredHoverTol = 1e-10;

/// The most centred hover input: maximise δ s.t. M_tt u = t^h, u_min + δ ≤ u ≤ u_max − δ (an LP
/// solved with Ipopt; the equalities reduced to Kᵀ M_tt u = Kᵀ t^h). A hover input strictly inside
/// the box exists iff margin > 0; used when M_tt⁺ t^h is not inside (e.g. after rotor failures).
[[nodiscard]] CentredHover centred_hover_input(const ActuationMatrix& M_tt, const Wrench& t_h, double u_min,
                                               double u_max);

}  // namespace dodeca::allocation
