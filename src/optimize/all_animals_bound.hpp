#pragma once
/// @file A bound of Program V.1 over every candidate of n modules, whatever its animal: the bound
/// of certify.hpp with the module positions replaced by what connectivity alone allows.
///
/// For a connected animal of n modules on the lattice (neighbour distance a) with centre of mass c,
/// ρ_i = ‖p_i − c‖ ≤ (1/n) Σ_j ‖p_i − p_j‖ ≤ (a/n) Σ_j dist(i, j) (graph distance), so
///     ρ_i ≤ a (n − 1)/2          (the distances from i sum to at most 1 + … + (n − 1)),
///     Σ_i ρ_i ≤ a (n² − 1)/3     (twice the Wiener index over n; a connected graph's is at most
///                                 the path's, n (n² − 1)/6, as its spanning trees' are larger).
/// A choice (rotor η, spin ε) at p has the column m(0) + (0, p × k_th η), so its term
/// max_u u⟨d, m⟩ is at most ψ_c(ρ) = max_± φ(⟨d, m_c(0)⟩ ± ρ ‖k_th η × d_τ‖), φ(x) = max(u_min x, u_max x),
/// convex and nondecreasing in ρ ≥ 0. The largest Σ_i ψ(ρ_i) over that polytope of ρ is at a
/// vertex: as many ρ_i = a (n − 1)/2 as the sum allows, one with the rest, the others 0. Every
/// direction d with ‖S d‖ > 0 then bounds the radius of every candidate by (that sum − ⟨d, t^h⟩)/‖S d‖
/// (the wake exclusion, ignored, only removes choices). Loose (it lets most modules sit at the end
/// of a straight arm at once), but it needs no animal: it is the bound of the animals that a
/// certification never reached.

#include <vector>

#include "dodeca/config/module_params.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "allocation_bound.hpp"

namespace dodeca::optimize::detail {

/// The largest ‖p_i − c‖ of a module of a connected n-module animal, metres.
[[nodiscard]] double largest_arm(int n, const ModuleParams& params);
/// The largest Σ_i ‖p_i − c‖ over the modules of a connected n-module animal, metres.
[[nodiscard]] double largest_arm_sum(int n, const ModuleParams& params);

/// The bound of the file comment for the torque or thrust objective, minimised over a set of
/// directions, inflated against rounding. Below zero: no candidate of n modules hovers.
[[nodiscard]] double all_animals_bound(int n, Objective objective, const ModuleParams& params,
                                       const std::vector<int>& allowed_rotors);

/// The same with an allocation row (allocation_bound.hpp, 6 DOF) in place of a direction. A choice's
/// term φ(‖Dᵀ m‖, ⟨ν, m⟩) at arm ρ is at most its three pieces with ‖Dᵀ m‖ ≤ ‖Dᵀ m(0)‖ + ρ ‖D_τᵀ [f]×‖₂
/// and |⟨ν, m⟩ − ⟨ν, m(0)⟩| ≤ ρ ‖f × ν_τ‖ (f = k_th η, the column's force): affine and nondecreasing
/// in ρ, so their maximum is convex and nondecreasing and the vertex argument above holds. Not
/// inflated.
[[nodiscard]] double all_animals_row_bound(int n, Objective objective, const ModuleParams& params,
                                           const std::vector<int>& allowed_rotors, const AllocationRow& row);

/// all_animals_row_bound minimised over rows (NLopt's derivative-free Sbplx from D = E/3, ν = 0),
/// inflated against rounding; +∞ if no row gave a finite bound.
[[nodiscard]] double all_animals_rows_bound(int n, Objective objective, const ModuleParams& params,
                                            const std::vector<int>& allowed_rotors);

}  // namespace dodeca::optimize::detail
