// Exact global authority (zonotope facets) against an independent qhull hull of all 2^n corners.
#include <gtest/gtest.h>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/hull.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/allocation/zonotope.hpp"
#include "dodeca/config/builtins.hpp"
#include "test_helpers.hpp"

namespace dodeca::allocation {
namespace {

/// Largest ball of range(M_tt) around t^h inside T from the qhull hull of the 2^n box corners.
double hull_sphere_radius(const PreparedProblem& p) {
  const int n = p.n();
  Eigen::MatrixXd pts(p.rank, 1 << n);
  for (int mask = 0; mask < (1 << n); ++mask) {
    Eigen::VectorXd u(n);
    for (int i = 0; i < n; ++i) u(i) = (mask >> i & 1) ? p.u_max : p.u_min;
    pts.col(mask) = p.K.transpose() * p.M_tt * u;
  }
  const Hull h = convex_hull(pts);
  const Eigen::VectorXd x = p.K.transpose() * p.t_h;
  return (-(h.normals.transpose() * x + h.offsets)).minCoeff();
}

TEST(GlobalAuthority, MatchesQhullOfAllCorners) {
  for (unsigned seed : {1u, 4u}) {
    const PreparedProblem p = prepare(testing::synthetic_problem(9, seed));
    const GlobalAuthority g = global_authority(p);
    ASSERT_EQ(g.status, SolveStatus::kOptimal);
    EXPECT_NEAR(g.sphere_radius, hull_sphere_radius(p), 1e-9 * g.sphere_radius);
    // T contains every T_C: the global ball is never smaller than that of a fixed matrix.
    const Authority a = authority(p, pseudo_inverse(p.M_tt));
    for (int k = 0; k < kNumSubspaces; ++k) EXPECT_GE(g.authority.radius[k], a.radius[k] * (1 - 1e-12));
  }
}

TEST(GlobalAuthority, QuadrotorAgainstQhullAndUniqueAllocation) {
  // With n = rank, M_tt restricted to the box is a bijection onto T and C = M_tt⁺ its inverse, so
  // T ∩ range(M_tt) = T_C ∩ range(M_tt): the fixed-matrix and global authorities must be equal.
  const PreparedProblem p = prepare(make_problem(builtin("quadrotor")));
  ASSERT_EQ(p.rank, 4);
  const GlobalAuthority g = global_authority(p);
  EXPECT_NEAR(g.sphere_radius, hull_sphere_radius(p), 1e-9 * g.sphere_radius);
  const Authority a = authority(p, pseudo_inverse(p.M_tt));
  for (int k = 0; k < kNumSubspaces; ++k) EXPECT_NEAR(g.authority.radius[k], a.radius[k], 1e-9 * (1 + a.radius[k]));
  EXPECT_EQ(g.authority[Subspace::kFx], 0.0);  // a flat quadrotor cannot push sideways
}

}  // namespace
}  // namespace dodeca::allocation
