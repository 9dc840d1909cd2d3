#pragma once
/// @file The 3-D Euler–Bernoulli beam element of the frame members (Section IV.A, fig. 11).
///
/// Conventions (used throughout dodeca::structure):
/// - Nodal DOF order per joint: [s_x, s_y, s_z, r_x, r_y, r_z] (translation, then the axis-angle
///   rotation), as in eq. (19). An element has 12 DOFs: joint a (e⁻) then joint b (e⁺).
/// - Local axes of a member from joint a to joint b: x̂ = (b − a)/L; ŷ = normalised (ẑ_ref × x̂)
///   with ẑ_ref the global +z, unless |x̂ · z| > kVerticalCosine, in which case ẑ_ref is the
///   global +x; ẑ = x̂ × ŷ. The rotation matrix `R_LG` has rows x̂, ŷ, ẑ (local = R_LG · global).
///   The tube section is axisymmetric, so the stiffness does not depend on this choice; the member
///   load components (shear, bending) do and are reported in these axes.
/// - Member load vector l_i (eq. 24): the generalised force exerted on the member at its end b
///   (joint e⁺) in local axes, [N, V_y, V_z, T, M_y, M_z]; N = EA/L · (elongation) is the axial
///   load, positive in tension, negative in compression.

#include <string>

#include "dodeca/config/module_params.hpp"
#include "dodeca/types.hpp"

namespace dodeca::structure {

/// 12 × 12 element matrices.
using BeamMatrix = Eigen::Matrix<double, 12, 12>;
/// Member load matrix: l = K_l · [u_a; u_b] (6 × 12), one block of K^mb (eq. 25).
using MemberLoadMatrix = Eigen::Matrix<double, 6, 12>;

/// When |x̂ · e_z| exceeds this, the local axes use e_x as reference instead of e_z.
inline constexpr double kVerticalCosine = 0.99;

/// Section and material of a prismatic member (all SI).
struct BeamSection {
  double area_m2 = 0.0;            ///< A
  double moment_y_m4 = 0.0;        ///< I_y (bending in the local x–z plane)
  double moment_z_m4 = 0.0;        ///< I_z (bending in the local x–y plane)
  double torsion_m4 = 0.0;         ///< torsion constant J
  double youngs_modulus_pa = 0.0;  ///< E
  double shear_modulus_pa = 0.0;   ///< G
  double density_kg_m3 = 0.0;      ///< ρ (only for the mass matrix, modal analysis)

  /// Reason the section is degenerate ("section.area_m2: must be finite and > 0, got 0"), or empty.
  [[nodiscard]] std::string validate() const;
};

/// Density of carbon-fibre tube used by the modal analysis when nothing else is given (kg/m³).
inline constexpr double kCarbonTubeDensity = 1600.0;

/// Thick-walled circular tube (fig. 11, docs/module_model.md): A = π(D² − d²)/4, I_y = I_z = π(D⁴ − d⁴)/64,
/// J = 2I (exact for a circular tube), d = D − 2·wall.
/// @throws InputError naming the field of `tube` at fault (wall ≥ radius, non-positive moduli...).
[[nodiscard]] BeamSection tube_section(const TubeParams& tube, double density_kg_m3 = kCarbonTubeDensity);

/// Local axes R_LG (rows x̂, ŷ, ẑ) of the member from `a` to `b` (see file comment).
/// @throws InputError if the points coincide or are not finite.
[[nodiscard]] Matrix3 member_axes(const Vector3& a, const Vector3& b);

/// Element stiffness in local axes (standard 3-D Euler–Bernoulli beam: axial EA/L, torsion GJ/L,
/// bending 12EI/L³, 6EI/L², 4EI/L, 2EI/L in both planes; McGuire, Gallagher & Ziemian, ch. 5).
[[nodiscard]] BeamMatrix local_beam_stiffness(const BeamSection& s, double length_m);

/// 12 × 12 transformation T = diag(R_LG, R_LG, R_LG, R_LG): u_local = T · u_global.
[[nodiscard]] BeamMatrix beam_transformation(const Matrix3& R_LG);

/// Element stiffness in global axes, Tᵀ k T, for the member from `a` to `b` (metres).
[[nodiscard]] BeamMatrix global_beam_stiffness(const BeamSection& s, const Vector3& a, const Vector3& b);

/// Member load matrix (rows 6..11 of k T): l = K_l [u_a; u_b] with l the member load vector of the
/// file comment. Row 0 gives the axial load (tension positive).
[[nodiscard]] MemberLoadMatrix member_load_matrix(const BeamSection& s, const Vector3& a, const Vector3& b);

/// Consistent mass matrix in local axes (Przemieniecki): translational ρAL terms and the polar
/// rotary inertia ρJL/3 for torsion. Used by the modal analysis.
[[nodiscard]] BeamMatrix local_beam_mass(const BeamSection& s, double length_m);

/// Consistent mass matrix in global axes, Tᵀ m T.
[[nodiscard]] BeamMatrix global_beam_mass(const BeamSection& s, const Vector3& a, const Vector3& b);

}  // namespace dodeca::structure
