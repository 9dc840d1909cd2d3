#pragma once
/// @file Closed-form control authority of a fixed allocation matrix (Definition III.6, Fig. 8).

#include <array>
#include <string>

#include "dodeca/allocation/problem.hpp"

namespace dodeca::allocation {

/// The subspaces of the actuation space on which authority is reported (Fig. 8).
enum class Subspace : int { kThrust3d = 0, kTorque3d, kFx, kFy, kFz, kTx, kTy, kTz };
inline constexpr int kNumSubspaces = 8;
/// JSON/CLI names, in Subspace order: thrust_3d, torque_3d, fx, fy, fz, tx, ty, tz.
[[nodiscard]] const std::array<const char*, kNumSubspaces>& subspace_names();
/// Orthogonal projector S on a subspace (diagonal 0/1 matrix).
[[nodiscard]] Matrix6 subspace_projector(Subspace s);

/// A subspace range(S) counts as inside range(M_tt) when ‖(I − H) S‖_F ≤ kSubspaceInRange ‖S‖_F
/// (H comes from an SVD with tol::kRankRelative, so a genuine inclusion gives ~1e-15).
inline constexpr double kSubspaceInRange = 1e-8;

/// Radii of the largest balls of each subspace around t^h that stay feasible (N for thrust, N m
/// for torque), in Subspace order.
struct Authority {
  std::array<double, kNumSubspaces> radius{};
  [[nodiscard]] double operator[](Subspace s) const { return radius[static_cast<std::size_t>(s)]; }
};

/// Radius of the largest ball B of range(S) with t^h + B ⊂ T_C (Definition III.6) whose commands
/// are also realised (B ⊂ range(M_tt)): ρ = min_j margin_j / ‖S C_jᵀ‖ (the support function of the
/// ball, as in the step from Program III.1 to III.2). If range(S) ⊄ range(M_tt) the vehicle cannot
/// produce the whole ball and the radius is 0 (e.g. f_x of a quadrotor).
/// @throws InputError if C has the wrong size.
[[nodiscard]] double ball_radius(const PreparedProblem& p, const AllocationMatrix& C, const Matrix6& S);

/// Authority of a fixed C on every subspace of Fig. 8.
[[nodiscard]] Authority authority(const PreparedProblem& p, const AllocationMatrix& C);

/// Radius r of the largest ellipse {t : √(tᵀQt) ≤ r, t ∈ range(Q)} around t^h inside T_C, i.e. 1/s
/// of Program III.3 at fixed C: r = min_j margin_j / √(C_j Q⁺ C_jᵀ). With Q = I this is the sphere
/// radius of Program III.2. Returns +∞ if C Q⁺ Cᵀ = 0.
[[nodiscard]] double ellipse_radius(const PreparedProblem& p, const AllocationMatrix& C, const Matrix6& Q);

/// Pseudo-inverse Q⁺ of a symmetric PSD matrix by eigen-decomposition with tol::kRankRelative.
/// @throws InputError naming `field` if Q is not symmetric, not PSD, zero or non-finite.
[[nodiscard]] Matrix6 psd_pseudo_inverse(const Matrix6& Q, const std::string& field = "Q");

}  // namespace dodeca::allocation
