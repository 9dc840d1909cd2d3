#pragma once
/// @file The row groups of the mixed-integer model (Program V.1 and eqs. 32–38, Fact V.2), each
/// appended to a LinearModel in the order solve_mip calls them. Internal (see model.hpp); the
/// structural rows of eqs. (40)–(44) are in structural.hpp.

#include <map>
#include <vector>

#include "model.hpp"

namespace dodeca::optimize::mip {

/// Eqs. (32)–(33): one option per placed site, Σ_k b_{s,k} = χ_s (the products χ^po χ^pd as one
/// binary), and Σ_s χ_s = n. N + 1 rows.
void add_placement_rows(const Layout& L, LinearModel& lp);

/// Eqs. (35)–(37): single-commodity flow to the root (γ_root = 1, the artificial sink): net
/// outflow of s ≤ χ_s (− n at the root), outflow ≤ (n − 1) χ_s. 2N rows.
void add_flow_rows(const Layout& L, int root, LinearModel& lp);

/// Eq. (38): χ_x + Σ_{k: x in the wake of (y, η_k)} b_{y,k} ≤ 1 for every ordered pair of
/// sites x ≠ y with at least one such option (wake model of `in_wake`).
void add_wake_rows(const Layout& L, const ModelData& d, double wake_disc_radius_m, LinearModel& lp);

/// Layer count: a binary ℓ_j per layer j of the sites (new columns, in order of first
/// appearance), χ_s ≤ ℓ_{layer(s)} and Σ_j ℓ_j ≤ max_layers. Returns layer → column of ℓ_j.
std::map<int, int> add_layer_rows(const Layout& L, const ModelData& d, int max_layers, LinearModel& lp);

/// Hover with a uniform input ū: w_{s,k} = ū b_{s,k} by big-M, ws_s = Σ_k w_{s,k} = ū χ_s, and
/// the 6 rows Σ a_{s,k} w_{s,k} + [0; z × (0, 0, W)] = (0, 0, W, 0, 0, 0) with
/// z = −(1/n) Σ x_s χ_s (eq. 34 with n fixed). 4N + NK + 6 rows.
void add_hover_rows(const Layout& L, const ModelData& d, LinearModel& lp);

/// Fact V.2, torque columns in the scaled variables D = r C_τ: Σ_k q_{s,k} = d_s,
/// |q_{s,k}| ≤ M_d b_{s,k}, M_tt(0) D = r E_τ (the z-terms of M_tt(z) C_τ vanish since
/// M_th C_τ = 0). 3N(2K + 1) + 3·(rows of H) rows.
void add_torque_allocation_rows(const Layout& L, const ModelData& d, LinearModel& lp);

/// Fact V.2, force columns C_f: |p_{s,k}| ≤ M_f b_{s,k}, M_th C_f = E_f and
/// M_to(0) C_f = −[z]× E_f (z from eq. 34). fcols·(2NK + rows of H) rows.
void add_force_allocation_rows(const Layout& L, const ModelData& d, LinearModel& lp);

/// The first `count` (≥ 6) of the 26 directions of {−1, 0, 1}³ \ 0, normalised: the 6 axes, then
/// the 12 edge and the 8 corner diagonals.
[[nodiscard]] std::vector<Vector3> initial_directions(int count);

/// Initial polyhedral outer approximation of the cones of Program V.1: without the perspective
/// formulation g·d_s ≤ ū − u_min, g·d_s ≤ u_max − ū per site and direction g; with it
/// w_{s,k} ≥ u_min b_{s,k} and g·q_{s,k} ≤ w_{s,k} − u_min b_{s,k}, g·q_{s,k} ≤ u_max b_{s,k} − w_{s,k}.
void add_initial_cone_rows(const Layout& L, const ModelData& d, int site_directions, int option_directions,
                           LinearModel& lp);

/// True when the sites and the rotors are invariant under the 120° rotation about z.
[[nodiscard]] bool rotation_invariant(const std::vector<LatticePoint>& sites, const std::vector<int>& rotors);

/// Symmetry breaking for the 120° rotation about z (lattice coordinates (i, j, k) → (k, i, j)):
/// Σ (i − j) χ ≥ 0 and Σ (i − k) χ ≥ 0, added only when the model is rotation_invariant.
/// Returns whether the rows were added.
bool add_symmetry_rows(const Layout& L, const ModelData& d, LinearModel& lp);

}  // namespace dodeca::optimize::mip
