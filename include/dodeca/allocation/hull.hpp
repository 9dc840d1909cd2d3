#pragma once
/// @file Convex hulls with qhull (libqhull_r): facets of point sets and vertices of bounded
/// polyhedra {x | A x ≤ b} with b > 0 (by polar duality). Used for the reachable sets of Fig. 10.

#include <Eigen/Dense>
#include <vector>

namespace dodeca::allocation {

/// A convex hull in dimension d: outward unit normals and offsets, n·x + offset ≤ 0 inside.
struct Hull {
  Eigen::MatrixXd normals;  ///< d × F
  Eigen::VectorXd offsets;  ///< F
  std::vector<std::vector<int>> facet_vertices;  ///< point indices of each facet
  std::vector<int> vertices;                     ///< indices of the input points that are hull vertices
  double volume = 0.0;
};

/// Hull of the columns of `points` (d × N, d ≥ 2, full-dimensional). Triangulated facets ("Qt").
/// @throws InputError for fewer than d + 1 points, d < 2 or a non-finite entry; SolverError if qhull
/// fails (points not full-dimensional), with qhull's exit code.
[[nodiscard]] Hull convex_hull(const Eigen::MatrixXd& points);

/// Vertices (d × V) of the bounded polyhedron {x | A x ≤ b} (A is m × d, all b > 0 so that 0 is
/// interior): the facets of conv{a_i / b_i} are the vertices −n_f / offset_f.
/// @throws InputError if b has the wrong size, an entry ≤ 0, or the polyhedron is unbounded;
/// SolverError if qhull fails.
[[nodiscard]] Eigen::MatrixXd polytope_vertices(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

}  // namespace dodeca::allocation
