#pragma once
/// @file Exact authority of the global reachable set T (Definition III.3), beyond the paper.
///
/// T = {M_tt u | u_min ≤ u ≤ u_max} is a zonotope: centre c = M_tt 1 (u_min + u_max)/2 and
/// generators g_i = M_tt e_i (u_max − u_min)/2. Inside range(M_tt) (dimension r, coordinates Kᵀ t)
/// every facet is parallel to r − 1 linearly independent generators, so its normal ν is orthogonal
/// to them and the facet pair lies at ±(νᵀc + Σ_i |νᵀ g_i|). The largest ball of a subspace S ⊂
/// range(M_tt) around t^h inside T therefore has radius
///   min over those ν of (Σ_i |νᵀ g_i| − |νᵀ (t^h − c)|) / ‖S K ν‖,
/// an exact finite computation over the C(n, r − 1) generator subsets (parallel generators merged).
/// This is the authority of ideal real-time allocation; the ratio to the authority of a fixed C
/// (authority.hpp) says what the matrix method gives up.

#include <cstdint>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/status.hpp"

namespace dodeca::allocation {

/// Options of global_authority.
struct ZonotopeOptions {
  /// Refuse (status kLimit) when C(n', r − 1) exceeds this (n' = generators after merging).
  std::uint64_t max_subsets = 50'000'000;
};

/// Exact authority of T per subspace (Fig. 8 subspaces), plus the sphere radius.
struct GlobalAuthority {
  Authority authority;        ///< largest ball of each subspace inside T (0 if not in range(M_tt))
  double sphere_radius = 0.0; ///< largest ball of range(M_tt) around t^h inside T
  std::uint64_t subsets = 0;  ///< generator subsets examined
  int facets = 0;             ///< distinct facet normals found (each counted once for ±ν)
  SolveStatus status = SolveStatus::kOptimal;  ///< kLimit if max_subsets was exceeded, kInfeasible if t^h ∉ T (beyond tol::kLpFeasibility relative)
  std::string message;
};

/// Exact global authority (see the file comment). Never throws for a prepared problem.
[[nodiscard]] GlobalAuthority global_authority(const PreparedProblem& p, const ZonotopeOptions& options = {});

}  // namespace dodeca::allocation
