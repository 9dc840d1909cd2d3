#pragma once
/// @file The dense-pseudo-inverse route (the baseline): K⁺ by a symmetric eigendecomposition, σ1
/// and σ2 by dense algebra. O(n³); for tests on small frames and the benchmark's baseline only.

#include "dodeca/structure/indicators.hpp"

namespace dodeca::structure {

/// Moore–Penrose pseudo-inverse of a symmetric PSD matrix by SelfAdjointEigenSolver; eigenvalues
/// below tol::kRankRelative · λ_max are treated as zero. `rank` (optional) receives the rank.
[[nodiscard]] MatrixX dense_pseudo_inverse(const MatrixX& K, int* rank = nullptr);

/// σ1, σ2 (and companions) of eqs. (28) and (31) formed densely from K⁺ = dense_pseudo_inverse(K).
struct DenseIndicators {
  int rank = 0;
  double sigma1 = 0.0;
  double sigma2 = 0.0;
  int worst_member = -1;
  double forces_to_rotations = 0.0;
  double moments_to_translations = 0.0;
  double moments_to_rotations = 0.0;
  MatrixX pinv;          ///< K⁺ (6n^jt × 6n^jt)
  MatrixX compliance;    ///< M^tr K⁺ M^trᵀ (3n^jt × 3n^jt)
  MatrixX axial_map;     ///< M^ax K^mb K⁺ M^trᵀ (n^mb × 3n^jt)
};

/// The dense route for a FrameAnalysis' matrices (K, axial rows). `balanced_forces_only` as in
/// StructureOptions; `companions` = false skips the three companion indicators (benchmark).
[[nodiscard]] DenseIndicators dense_indicators(const FrameAnalysis& fa, bool balanced_forces_only = false,
                                               bool companions = true);

}  // namespace dodeca::structure
