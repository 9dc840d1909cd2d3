#pragma once
/// @file The lattice P of module positions (Definition II.7, Fact II.4) in integer coordinates.
///
/// Lattice coordinates (i, j, k) with i + j + k even; neighbours differ by a permutation of
/// (±1, ±1, 0). Body-frame position in inradius units: p = kCubeEdge · R_BS · (i, j, k) (the lattice
/// is the face-centred cubic lattice of the connection cube, docs/notation.md). Layer = (i + j + k) / 2.

#include <array>
#include <string>

#include "dodeca/types.hpp"

namespace dodeca::geometry {

/// Edge of the connection cube, inradius units: 2 / r₀ = 1.4530851.
inline constexpr double kCubeEdge = 2.0 / 1.3763819204711735382;
/// Length of a connection translation: √2 · kCubeEdge = 2.054973.
inline constexpr double kNeighbourDistance = 1.4142135623730950488 * kCubeEdge;
/// Vertical distance between adjacent layers: (2/√3) · kCubeEdge = 1.677878.
inline constexpr double kLayerSpacing = 1.1547005383792515290 * kCubeEdge;

inline constexpr int kNumNeighbours = 12;

/// The 12 neighbour offsets: permutations of (±1, ±1, 0).
[[nodiscard]] const std::array<LatticePoint, kNumNeighbours>& neighbour_offsets();

/// True if i + j + k is even.
[[nodiscard]] bool is_lattice_point(const LatticePoint& q) noexcept;

/// Body-frame position (inradius units) of lattice point `q` (parity is not checked).
[[nodiscard]] Vector3 lattice_to_body(const LatticePoint& q);

/// Inverse of lattice_to_body: the lattice point at `p`, or throws InputError naming `what` if `p`
/// is not within `tol` of a lattice point.
[[nodiscard]] LatticePoint body_to_lattice(const Vector3& p, double tol, const std::string& what);

/// Layer index (i + j + k) / 2 of a lattice point.
[[nodiscard]] int layer_of(const LatticePoint& q) noexcept;

/// True if a and b are lattice neighbours (connected modules): they differ by a permutation of
/// (±1, ±1, 0). Inline: the connectivity and shape checks call it for every pair of a candidate.
[[nodiscard]] inline bool are_neighbours(const LatticePoint& a, const LatticePoint& b) noexcept {
  int ones = 0, zeros = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const int d = a[i] - b[i];
    ones += d == 1 || d == -1;
    zeros += d == 0;
  }
  return ones == 2 && zeros == 1;
}

[[nodiscard]] LatticePoint operator+(const LatticePoint& a, const LatticePoint& b) noexcept;
[[nodiscard]] LatticePoint operator-(const LatticePoint& a, const LatticePoint& b) noexcept;

/// Image of a lattice point under the 120° rotation about +z (which maps the lattice to itself:
/// cyclic permutation (i, j, k) -> (k, i, j)).
[[nodiscard]] LatticePoint rotate_120_about_z(const LatticePoint& q) noexcept;

}  // namespace dodeca::geometry
