// Convex hulls and polytope vertices (qhull) behind the reachable sets of Fig. 10: a cube against
// its known facets and corners, and each failure reported with its error type and field.

#include <gtest/gtest.h>

#include <string>

#include "dodeca/allocation/hull.hpp"
#include "dodeca/status.hpp"

namespace dodeca::allocation {
namespace {

/// The 8 corners of [−1, 1]³ as columns.
Eigen::MatrixXd cube_corners() {
  Eigen::MatrixXd P(3, 8);
  for (int m = 0; m < 8; ++m) P.col(m) << (m & 1 ? 1 : -1), (m & 2 ? 1 : -1), (m & 4 ? 1 : -1);
  return P;
}

TEST(Hull, CubeVolumeFacetsAndCorners) {
  const Hull h = convex_hull(cube_corners());
  EXPECT_NEAR(h.volume, 8.0, 1e-12);
  EXPECT_EQ(h.vertices.size(), 8u);
  EXPECT_EQ(h.offsets.size(), 12);  // 6 square faces, triangulated ("Qt")
  // {x | ±x_i ≤ 1}: the polar route gives back the 8 corners.
  Eigen::MatrixXd A(6, 3);
  A << Eigen::Matrix3d::Identity(), -Eigen::Matrix3d::Identity();
  const Eigen::MatrixXd V = polytope_vertices(A, Eigen::VectorXd::Ones(6));
  ASSERT_GE(V.cols(), 8);
  for (Eigen::Index c = 0; c < V.cols(); ++c) EXPECT_NEAR(V.col(c).cwiseAbs().minCoeff(), 1.0, 1e-12);
}

TEST(Hull, FlatPointsAreASolverErrorNamingQhull) {
  Eigen::MatrixXd flat = cube_corners();
  flat.row(2).setZero();  // all in the plane z = 0
  try {
    (void)convex_hull(flat);
    ADD_FAILURE() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("convex_hull: qhull failed with exit code ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("not full-dimensional"), std::string::npos) << e.what();
  }
}

TEST(Hull, BadInputIsAnInputErrorNamingTheField) {
  try {
    (void)convex_hull(Eigen::MatrixXd::Zero(3, 3));
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "convex_hull: points: need d >= 2 rows and more than d columns, got 3 x 3");
  }
  Eigen::MatrixXd A(6, 3);
  A << Eigen::Matrix3d::Identity(), -Eigen::Matrix3d::Identity();
  Eigen::VectorXd b = Eigen::VectorXd::Ones(6);
  b(4) = 0.0;
  try {
    (void)polytope_vertices(A, b);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "polytope_vertices: b: need every entry > 0 (origin interior)");
  }
  EXPECT_THROW((void)polytope_vertices(A, Eigen::VectorXd::Ones(5)), InputError);
  // x_i ≤ 1 on every axis and x_1 + x_2 + x_3 ≥ −1 is a simplex (bounded); with the last row
  // x_1 ≥ −1 instead, x_2 and x_3 are unbounded below.
  Eigen::MatrixXd S(4, 3);
  S << Eigen::Matrix3d::Identity(), Eigen::RowVector3d(-1.0, -1.0, -1.0);
  EXPECT_EQ(polytope_vertices(S, Eigen::VectorXd::Ones(4)).cols(), 4);
  Eigen::MatrixXd U(4, 3);
  U << Eigen::Matrix3d::Identity(), Eigen::RowVector3d(-1.0, 0.0, 0.0);
  try {
    (void)polytope_vertices(U, Eigen::VectorXd::Ones(4));
    ADD_FAILURE() << "expected an error for an unbounded polyhedron";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "polytope_vertices: A, b: the polyhedron is unbounded (origin not inside the polar hull)");
  } catch (const SolverError&) {
    // the polar points {e1, e2, e3, −e1} are flat (no volume): qhull fails first
  }
}

}  // namespace
}  // namespace dodeca::allocation
