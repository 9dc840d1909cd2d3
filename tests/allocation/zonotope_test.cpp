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
    const Authority a = authority(p, dynamics::pseudo_inverse(p.M_tt));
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
  const Authority a = authority(p, dynamics::pseudo_inverse(p.M_tt));
  for (int k = 0; k < kNumSubspaces; ++k) EXPECT_NEAR(g.authority.radius[k], a.radius[k], 1e-9 * (1 + a.radius[k]));
  EXPECT_EQ(g.authority[Subspace::kFx], 0.0);  // a flat quadrotor cannot push sideways
}

/// Fast route (plane per (r − 2)-subset, threads) against the direct SVD per (r − 1)-subset.
void expect_same(const GlobalAuthority& a, const GlobalAuthority& b) {
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.total_subsets, b.total_subsets);
  EXPECT_NEAR(a.sphere_radius, b.sphere_radius, 1e-10 * (1 + b.sphere_radius));
  for (int k = 0; k < kNumSubspaces; ++k)
    EXPECT_NEAR(a.authority.radius[k], b.authority.radius[k], 1e-10 * (1 + b.authority.radius[k])) << k;
}

TEST(GlobalAuthority, FastRouteMatchesDirectEnumeration) {
  for (unsigned seed : {2u, 3u, 5u}) {
    for (int n : {7, 11, 16}) {
      const PreparedProblem p = prepare(testing::synthetic_problem(n, seed));
      const GlobalAuthority ref = global_authority_by_subsets(p);
      ZonotopeOptions one;
      one.threads = 1;
      ZonotopeOptions two;
      two.threads = 2;
      const GlobalAuthority a = global_authority(p, one), b = global_authority(p, two);
      expect_same(a, ref);
      // Threads only split the enumeration: the minima are the same numbers.
      EXPECT_EQ(a.sphere_radius, b.sphere_radius);
      EXPECT_EQ(a.authority.radius, b.authority.radius);
      EXPECT_EQ(a.subsets, a.total_subsets);
    }
  }
  // Rank-deficient and symmetric vehicles (rank 4 with parallel generators; degenerate facets).
  for (const char* name : {"quadrotor", "hexarotor", "hexarotor-6dof", "tetra-deca", "array-4x4", "omni-12"}) {
    const PreparedProblem p = prepare(make_problem(builtin(name)));
    SCOPED_TRACE(name);
    expect_same(global_authority(p), global_authority_by_subsets(p));
  }
}

TEST(GlobalAuthority, TimeBudgetGivesCertifiedBracket) {
  const PreparedProblem p = prepare(testing::synthetic_problem(40, 9));
  const GlobalAuthority exact = global_authority(p);
  ASSERT_EQ(exact.status, SolveStatus::kOptimal);
  ZonotopeOptions o;
  o.max_seconds = 1e-9;  // stops at the first time check
  o.threads = 1;
  const GlobalAuthority b = global_authority(p, o);
  ASSERT_EQ(b.status, SolveStatus::kLimit);
  EXPECT_GT(b.subsets, 0u);
  EXPECT_LT(b.subsets, b.total_subsets);
  EXPECT_LE(b.sphere_radius, exact.sphere_radius * (1 + 1e-12));
  EXPECT_GE(b.sphere_upper, exact.sphere_radius * (1 - 1e-12));
  for (int k = 0; k < kNumSubspaces; ++k) {
    EXPECT_LE(b.authority.radius[k], exact.authority.radius[k] * (1 + 1e-12) + 1e-300) << k;
    EXPECT_GE(b.upper.radius[k], exact.authority.radius[k] * (1 - 1e-12)) << k;
  }
}

TEST(GlobalAuthority, ProgressReportsEveryCandidate) {
  const PreparedProblem p = prepare(testing::synthetic_problem(30, 4));
  std::uint64_t last_done = 0, last_total = 0;
  ZonotopeOptions o;
  o.progress = [&](std::uint64_t d, std::uint64_t t) {
    EXPECT_GE(d, last_done);  // monotone
    last_done = d;
    last_total = t;
  };
  const GlobalAuthority g = global_authority(p, o);
  EXPECT_EQ(last_total, g.total_subsets);
  EXPECT_EQ(last_done, g.total_subsets);  // the last call comes after the enumeration ended
}

TEST(GlobalAuthority, InvalidOptionsNamed) {
  const PreparedProblem p = prepare(testing::synthetic_problem(8, 1));
  ZonotopeOptions o;
  o.max_seconds = -1;
  try {
    (void)global_authority(p, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_seconds"), std::string::npos);
  }
}

}  // namespace
}  // namespace dodeca::allocation
