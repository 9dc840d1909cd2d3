#pragma once
/// @file Named numerical tolerances. No bare tolerance literal appears elsewhere in the library.

namespace dodeca::tol {

/// Geometric identity of points in inradius units (vertices, joints, lattice positions).
/// Module coordinates are O(10); double round-off is ~1e-15 relative, so 1e-9 is safe.
inline constexpr double kGeometry = 1e-9;

/// Rank decisions (DOF, projector on range(M_tt)): singular value sigma_i counts when
/// sigma_i > kRankRelative * sigma_max. Structurally missing directions of M_tt come out at
/// ~1e-15 * sigma_max, the weakest genuine ones of any realistic vehicle above 1e-6 * sigma_max.
inline constexpr double kRankRelative = 1e-9;

/// A 6 × n M_tt whose Gram matrix M_tt M_ttᵀ has λ_min ≥ kGramFullRankRatio · λ_max has rank 6
/// without an SVD: then σ_min / σ_max ≥ 1e-3, six orders of magnitude above kRankRelative, which
/// eigenvalues of the Gram matrix (absolute error ≈ n ε λ_max) cannot misjudge. The rank decision
/// is the SVD's; only its cost is saved (the configuration search decides it for every candidate).
inline constexpr double kGramFullRankRatio = 1e-6;

/// Default angular tolerance when matching a rotor direction of a file to H (docs/configuration.md).
inline constexpr double kRotorMatchDeg = 0.5;

/// Feasibility of linear equalities / bounds in LP results (hover feasibility), relative to
/// the magnitude of the data (N, N m).
inline constexpr double kLpFeasibility = 1e-7;

/// A hover input within this fraction of the input range of a bound counts as on the bound
/// (Programs III.2–III.4 need u^h strictly inside). u^h = M_tt⁺ t^h is exact only to round-off:
/// a module that takes no part in hover comes out at ±1e-16, and its sign would otherwise decide
/// feasibility, with an authority of that size (and differently after a translation).
inline constexpr double kHoverMargin = 1e-9;

/// Check of an orthogonal rotation matrix (R^T R = I, det R = 1).
inline constexpr double kRotation = 1e-12;

/// Symmetry of input matrices (inertia, covariance), relative to their norm.
inline constexpr double kSymmetric = 1e-12;

/// Numbers written to files or drawn as labels that are closer to zero than this print as 0 (no
/// "-0" and no 1e-17 round-off noise).
inline constexpr double kPrintZero = 1e-12;

}  // namespace dodeca::tol
