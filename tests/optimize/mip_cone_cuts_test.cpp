// The cone cut generator of the mixed-integer model: at an LP point outside the cones of
// Program V.1 its tangent cuts separate the point, and every point of the cones satisfies them.

#include <gtest/gtest.h>

#include <OsiRowCut.hpp>

#include "optimize/mip/cone_cuts.hpp"
#include "mip_parts.hpp"

namespace dodeca::optimize {
namespace {

using mip_test::feasible_with;
using mip_test::four_dof;
using mip_test::model_of;
using mip_test::rhombus;

/// a·x of a row cut.
double activity(const OsiRowCut& c, const std::vector<double>& x) {
  const CoinPackedVector& row = c.row();
  double s = 0.0;
  for (int i = 0; i < row.getNumElements(); ++i) s += row.getElements()[i] * x[static_cast<std::size_t>(row.getIndices()[i])];
  return s;
}

/// x with every option vector q_{s,k} scaled into its cone (onto the boundary if outside).
std::vector<double> into_cones(const mip::Layout& L, std::vector<double> x, double u_min, double u_max) {
  for (int s = 0; s < L.N; ++s)
    for (int k = 0; k < L.K; ++k) {
      const double w = x[static_cast<std::size_t>(L.w(s, k))], b = x[static_cast<std::size_t>(L.b(s, k))];
      const double margin = std::min(w - u_min * b, u_max * b - w);
      Vector3 q(x[static_cast<std::size_t>(L.q(s, k, 0))], x[static_cast<std::size_t>(L.q(s, k, 1))],
                x[static_cast<std::size_t>(L.q(s, k, 2))]);
      if (q.norm() > margin) q *= std::max(margin, 0.0) / q.norm();
      for (int c = 0; c < 3; ++c) x[static_cast<std::size_t>(L.q(s, k, c))] = q(c);
    }
  // d_s = Σ_k q_{s,k} (at b integral one option is on; the others have q = 0 within big-M rows).
  for (int s = 0; s < L.N; ++s)
    for (int c = 0; c < 3; ++c) {
      double sum = 0.0;
      for (int k = 0; k < L.K; ++k) sum += x[static_cast<std::size_t>(L.q(s, k, c))];
      x[static_cast<std::size_t>(L.d(s, c))] = sum;
    }
  return x;
}

TEST(MipConeCuts, TangentCutsSeparateAPointOutsideTheCones) {
  // The rhombus with the quadrotor's spins fixed: the LP optimum over the initial outer
  // approximation (6 option directions) leaves the true cones.
  MipOptions o = four_dof(rhombus(), 4);
  o.fixed_positions = true;
  const ModuleParams params;
  const mip::Model m = model_of(o, params);
  std::vector<double> x;
  ASSERT_TRUE(feasible_with(m, m.lp, mip_test::quadrotor_modules(), &x));
  const double v = mip::cone_violation(m.L, x.data(), params.u_min, params.u_max);
  ASSERT_GT(v, o.cone_violation);
  mip::ConeCuts gen(m.L, params.u_min, params.u_max, o.cone_violation);
  OsiCuts cs;
  gen.generate_at(x.data(), cs);
  ASSERT_GT(cs.sizeRowCuts(), 0);
  EXPECT_EQ(gen.added(), cs.sizeRowCuts());
  // Each cut is violated at x; the deepest by the cone violation (cuts are normalised in q).
  double deepest = 0.0;
  const std::vector<double> inside = into_cones(m.L, x, params.u_min, params.u_max);
  EXPECT_LE(mip::cone_violation(m.L, inside.data(), params.u_min, params.u_max), 1e-12);
  for (int i = 0; i < cs.sizeRowCuts(); ++i) {
    const OsiRowCut& c = cs.rowCut(i);
    EXPECT_TRUE(c.globallyValid());
    EXPECT_GT(activity(c, x), c.ub());
    deepest = std::max(deepest, activity(c, x) - c.ub());
    EXPECT_LE(activity(c, inside), c.ub() + 1e-12);  // valid on the cones
  }
  EXPECT_NEAR(deepest, v * (params.u_max - params.u_min), 1e-9);
  // A point inside every cone gets no cut.
  OsiCuts none;
  gen.generate_at(inside.data(), none);
  EXPECT_EQ(none.sizeRowCuts(), 0);
}

TEST(MipConeCuts, CuttingConvergesToTheExactValue) {
  // Cut and re-solve at the fixed configuration until the point lies in the cones: the model's r
  // then equals the exact Program III.3 value (the outer approximation is exact at the point).
  MipOptions o = four_dof(rhombus(), 4);
  o.fixed_positions = true;
  const ModuleParams params;
  const mip::Model m = model_of(o, params);
  const auto quad = mip_test::quadrotor_modules();
  OsiClpSolverInterface lp;
  mip_test::solve_relaxation(m, lp, &quad);
  mip::ConeCuts gen(m.L, params.u_min, params.u_max, o.cone_violation);
  int rounds = 0;
  for (; rounds < 500 && lp.isProvenOptimal(); ++rounds) {
    OsiCuts cs;
    gen.generate_at(lp.getColSolution(), cs);
    if (cs.sizeRowCuts() == 0) break;
    lp.applyCuts(cs);
    lp.resolve();
  }
  ASSERT_TRUE(lp.isProvenOptimal());
  EXPECT_LE(mip::cone_violation(m.L, lp.getColSolution(), params.u_min, params.u_max), o.cone_violation);
  const Score exact = score(quad, params, Objective::kTorque, o.constraints);
  ASSERT_TRUE(exact.feasible);
  const double r = lp.getColSolution()[m.L.r];
  std::printf("%d rounds, %d cuts: r %.9g exact %.9g\n", rounds, gen.added(), r, exact.value);
  EXPECT_NEAR(r, exact.value, 1e-6 * exact.value);  // cut tolerance 1e-7 of u_max − u_min
}

}  // namespace
}  // namespace dodeca::optimize
