#pragma once
/// @file The symmetries of the lattice P, of H and of the vertical: the group that maps every
/// candidate of Program V.1 to one of the same value.
///
/// The point group of P (Fact II.4, lattice coordinates (i, j, k) with i + j + k even) is the 48
/// signed permutations of the coordinates (the full octahedral group O_h of the connection cube).
/// A map of the body frame relates candidates only when it also maps H (the vertices of D) to
/// itself: of the 48, the 24 of the pyritohedral group T_h do (D's symmetry group I_h meets O_h in
/// T_h). The hover wrench t^h = (0, 0, m g, 0, 0, 0) (eq. 10) and the upward rotor set single out
/// +z, so only the maps of T_h fixing +z keep the value: the rotations by 0°, 120° and 240° about z.
/// T_h has no reflection fixing +z (its mirrors are the three coordinate planes of the standard
/// frame, none of which contains the top vertex (1, 1, 1)), so a reflection, which would have to swap
/// every spin to keep the drag torques (torque is an axial vector), never applies. The group of
/// Program V.1 is therefore C_3, of order 3; `vertical_symmetries` computes it from these
/// definitions rather than assuming it.

#include <array>
#include <vector>

#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/types.hpp"

namespace dodeca::geometry {

/// One orthogonal map g of the body frame that maps P to P (fixing the origin) and H to H.
struct LatticeSymmetry {
  std::array<std::array<int, 3>, 3> lattice{};  ///< g in lattice coordinates: a signed permutation
  Matrix3 body = Matrix3::Identity();           ///< g in the body frame
  bool reflection = false;                      ///< det g = −1: a candidate's spins swap under g
  std::array<int, kNumDirections> rotor{};      ///< rotor[r] = index of g η_r in H
  [[nodiscard]] LatticePoint apply(const LatticePoint& q) const noexcept;
};

/// The 24 maps of the lattice's point group that also map H to itself (T_h), identity first.
[[nodiscard]] const std::vector<LatticeSymmetry>& lattice_rotor_symmetries();

/// The maps of `lattice_rotor_symmetries` that fix +z (identity first): the symmetry group of
/// Program V.1 under the hover wrench along +z, C_3 = {0°, 120°, 240°} about z.
[[nodiscard]] const std::vector<LatticeSymmetry>& vertical_symmetries();

}  // namespace dodeca::geometry
