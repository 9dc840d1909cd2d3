#pragma once
/// @file Connections between modules (Definitions II.2–II.4, Fact II.2).

#include <array>
#include <vector>

#include "dodeca/geometry/rotation_group.hpp"

namespace dodeca::geometry {

inline constexpr int kNumCubeVertices = 8;
inline constexpr int kNumCubeEdges = 12;
/// |C| = 60 rotations × 12 faces × 5 non-adjacent pairs per face (Definition II.3).
inline constexpr int kNumConnections = kGroupOrder * kNumFaces * 5;

/// A connection c_{R,{g,h}} = f_{R, g+h} (Definition II.3): g, h non-adjacent vertices of one face.
struct Connection {
  int rotation;       ///< index in rotation_group()
  int g, h;           ///< vertex indices, g < h
  Vector3 translation;  ///< g + h (inradius units)
};

/// The connection cube V^cube (Fact II.2): images of the standard (±1,±1,±1), contains vertex 0.
struct ConnectionCube {
  std::array<int, kNumCubeVertices> vertices;           ///< indices into V^D
  std::array<std::array<int, 2>, kNumCubeEdges> edges;  ///< E^cube as pairs of vertex indices
  std::array<Vector3, kNumCubeEdges> translations;      ///< C̄^tr: g + h for each cube edge
  std::array<int, kNumCubeEdges> edge_face;             ///< the face of D containing each cube edge
};

[[nodiscard]] const ConnectionCube& connection_cube();

/// All 3600 connections of Definition II.3 (every rotation, face and non-adjacent pair).
[[nodiscard]] std::vector<Connection> all_connections();

/// The 12 connection translations g+h of C̄^tr (Definition II.4), inradius units.
[[nodiscard]] const std::array<Vector3, kNumCubeEdges>& connection_translations();

}  // namespace dodeca::geometry
