#pragma once
/// @file Moore–Penrose allocation and the projector on range(M_tt) (Section III.A–B, Fact III.1).
/// Part of the dynamics library: the vehicle summary reports the minimum-norm hover input, and the
/// allocation programs of Section III, built on these functions, depend on dynamics.

#include <optional>

#include "dodeca/tolerances.hpp"
#include "dodeca/types.hpp"

namespace dodeca::dynamics {

/// Moore–Penrose inverse M_tt⁺ (n × 6) by SVD, singular values below
/// tol::kRankRelative · σ_max treated as zero (Fact III.2: a proper allocation matrix); a matrix
/// that gram_proves_full_rank is decomposed from its Gram matrix instead, the SVD's rank decision.
[[nodiscard]] AllocationMatrix pseudo_inverse(const ActuationMatrix& M_tt);

/// Orthogonal projector H on range(M_tt) (6 × 6), from the same SVD and threshold (Fact III.1).
[[nodiscard]] Matrix6 range_projector(const ActuationMatrix& M_tt);

/// Orthonormal basis K (6 × rank) of range(M_tt); H = K Kᵀ.
[[nodiscard]] Eigen::Matrix<double, 6, Eigen::Dynamic> range_basis(const ActuationMatrix& M_tt);

/// Everything the allocation programs derive from the SVD of M_tt, from one decomposition
/// (same threshold and Gram route as above): callers needing several of them pay for one, not three.
struct RangeDecomposition {
  Eigen::Matrix<double, 6, Eigen::Dynamic> K;  ///< orthonormal basis of range(M_tt), as range_basis
  VectorX singular_values;                     ///< all of them, descending
  int rank = 0;
  AllocationMatrix pinv;                       ///< M_tt⁺, as pseudo_inverse
};

/// True when the ascending eigenvalues of the Gram matrix M_tt M_ttᵀ (6 × 6) prove rank 6 without
/// an SVD: λ_min ≥ tol::kGramFullRankRatio · λ_max > 0. Shared by range_decomposition and
/// degrees_of_freedom, so both take the Gram route for the same matrices.
[[nodiscard]] inline bool gram_proves_full_rank(const Eigen::Matrix<double, 6, 1>& ascending_eigenvalues) noexcept {
  return ascending_eigenvalues(5) > 0.0 && ascending_eigenvalues(0) >= tol::kGramFullRankRatio * ascending_eigenvalues(5);
}

/// The decomposition above. @throws InputError for an empty or non-finite M_tt.
[[nodiscard]] RangeDecomposition range_decomposition(const ActuationMatrix& M_tt);

/// The Gram matrix G = M_tt M_ttᵀ of a 6 × n M_tt whose rank 6 its Cholesky factor proves.
struct FullRankGram {
  Matrix6 inverse;     ///< G⁻¹
  double trace = 0.0;  ///< tr G = Σ σ_i², so σ_max ≤ √tr G ≤ √6 σ_max
};

/// Rank 6 without an eigen solve: λ_max ≤ tr G and λ_min ≥ 1 / tr G⁻¹, so
/// tr G · tr G⁻¹ ≤ 1 / tol::kGramFullRankRatio implies gram_proves_full_rank (the rank of
/// range_decomposition and degrees_of_freedom). The bound is at most 36 times looser than
/// λ_max / λ_min, so some rank-6 matrices it cannot prove: nullopt, and the caller takes
/// range_decomposition. A fraction of range_decomposition's cost; the search prepares every
/// candidate through it (allocation::RangeBasis::kAnyWhenFullRank).
/// @throws InputError for an empty or non-finite M_tt.
[[nodiscard]] std::optional<FullRankGram> full_rank_gram(const ActuationMatrix& M_tt);

/// M_tt⁺ t = M_ttᵀ G⁻¹ t from full_rank_gram, refined once (u ← u + M_ttᵀ G⁻¹ (t − M_tt u)),
/// without forming M_tt⁺: the minimum-norm solution of M_tt u = t.
[[nodiscard]] VectorX min_norm_solution(const ActuationMatrix& M_tt, const FullRankGram& gram, const Wrench& t);

/// Residuals of the two conditions of Fact III.1 for a candidate allocation matrix C.
struct ProperCheck {
  double allocation_residual = 0.0;  ///< ‖M_tt C − H‖_max (Definition III.4 ⇔ M_tt C = H)
  double proper_residual = 0.0;      ///< ‖C H − C‖_max (Definition III.5 ⇔ C H = C)
  double scale = 1.0;                ///< ‖M_tt⁺‖_max: natural size of the entries of C
  /// True if both residuals are ≤ `tol` (absolute for the first; the second relative to `scale`).
  [[nodiscard]] bool ok(double tol) const noexcept {
    return allocation_residual <= tol && proper_residual <= tol * scale;
  }
};

/// Checks Fact III.1: is C a proper control allocation matrix of M_tt?
/// @throws InputError if C is not n × 6 with n = M_tt.cols() or has a non-finite entry.
[[nodiscard]] ProperCheck check_proper(const ActuationMatrix& M_tt, const AllocationMatrix& C);

}  // namespace dodeca::dynamics
