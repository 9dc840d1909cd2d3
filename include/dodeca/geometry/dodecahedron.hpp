#pragma once
/// @file The canonical regular dodecahedron D (Section II.A.1, docs/notation.md).
///
/// Convention: start from the standard vertices (±1,±1,±1), (0,±1/φ,±φ), (±1/φ,±φ,0), (±φ,0,±1/φ);
/// rotate by R_BS whose rows are e_x = (1,−1,0)/√2, e_y = (1,1,−2)/√6, e_z = (1,1,1)/√3 (so the
/// standard vertex (1,1,1) is the top vertex, on +z); scale by 1/r₀ (r₀ the inradius of the standard
/// one) so that D has inradius 1. All lengths of the geometry module are in inradius units.

#include <array>
#include <vector>

#include "dodeca/types.hpp"

namespace dodeca::geometry {

inline constexpr int kNumVertices = 20;
inline constexpr int kNumEdges = 30;
inline constexpr int kNumFaces = 12;

/// Golden ratio φ.
inline constexpr double kPhi = 1.6180339887498948482;
/// Inradius of the standard dodecahedron with vertices (±1,±1,±1), ... (edge 2/φ): φ / √(3 − φ).
inline constexpr double kStandardInradius = 1.3763819204711735382;
/// Edge length of D (inradius 1).
inline constexpr double kEdgeLength = 2.0 / (kPhi * kStandardInradius);
/// Circumradius of D (inradius 1).
inline constexpr double kCircumradius = 1.7320508075688772935 / kStandardInradius;

/// Geometry and topology of D: V^D, E^D, F^D. Immutable; obtain with `dodecahedron()`.
struct Dodecahedron {
  /// V^D in the body frame, inradius 1. Index 0 is the top vertex (0, 0, circumradius).
  std::array<Vector3, kNumVertices> vertices;
  /// Standard (pre-rotation, unscaled) coordinates of each vertex, same order.
  std::array<Vector3, kNumVertices> standard_vertices;
  /// E^D: pairs of vertex indices at distance kEdgeLength, i < j, sorted.
  std::array<std::array<int, 2>, kNumEdges> edges;
  /// F^D: five vertex indices per face, in cyclic order around the face.
  std::array<std::array<int, 5>, kNumFaces> faces;
  /// Outward unit normal of each face.
  std::array<Vector3, kNumFaces> face_normals;
};

/// The canonical dodecahedron D, built once (thread-safe) and checked when built.
[[nodiscard]] const Dodecahedron& dodecahedron();

/// Rotation R_BS from standard coordinates to the body frame (rows e_x, e_y, e_z of docs/notation.md).
[[nodiscard]] Matrix3 standard_to_body();

/// Index of the vertex of D at `p` (inradius units, body frame), or -1 if none within `tol`.
[[nodiscard]] int find_vertex(const Vector3& p, double tol);

}  // namespace dodeca::geometry
