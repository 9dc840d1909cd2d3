#pragma once
/// @file The rotation group S^D of the dodecahedron (Definition II.1, Fact II.1).

#include <array>
#include <vector>

#include "dodeca/geometry/dodecahedron.hpp"

namespace dodeca::geometry {

inline constexpr int kGroupOrder = 60;

/// One element of S^D: the rotation and the vertex permutation it induces
/// (R * vertices[i] == vertices[perm[i]]).
struct GroupElement {
  Matrix3 R;
  std::array<int, kNumVertices> perm;
};

/// S^D: the 60 rotations mapping V^D to itself, in the body frame. Element 0 is the identity.
/// Built once by generating from two rotations and checked when built (closure, order 60,
/// det = +1, orthogonality); a failed check throws std::logic_error.
[[nodiscard]] const std::vector<GroupElement>& rotation_group();

/// Index in rotation_group() of `R`, or -1 if `R` is not an element (within tol::kGeometry).
[[nodiscard]] int find_group_element(const Matrix3& R);

}  // namespace dodeca::geometry
