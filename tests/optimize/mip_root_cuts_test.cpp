// The root cut loop of the mixed-integer model: every pass's LP value bounds the optimum (checked
// against the enumeration), the bounds only fall, the loop converges, and at a fixed placement it
// reaches the exact Program III.3 value; solve_mip gives the same optimum with and without it.

#include <gtest/gtest.h>

#include <vector>

#include "dodeca/optimize/mip.hpp"
#include "optimize/mip/root_cuts.hpp"
#include "mip_parts.hpp"

namespace dodeca::optimize {
namespace {

using mip_test::four_dof;
using mip_test::hexagon;
using mip_test::model_of;

/// Relative slack of an LP value against an exact one (Clp's tolerances, 1e-7 cone cuts).
constexpr double kLpSlack = 1e-6;
/// Budgets that make a run machine independent (no wall clock decides).
constexpr double kNoWallClock = 1e6;
constexpr long long kProofNodes = 5000;
constexpr int kManyPasses = 400;

TEST(MipRootCuts, EveryPassBoundsTheEnumeratedOptimumAndTheBoundsFall) {
  const MipOptions o = four_dof(hexagon(), 4);
  const ModuleParams params;
  const mip::Model m = model_of(o, params);
  OsiClpSolverInterface lp;
  mip_test::solve_relaxation(m, lp);
  ASSERT_TRUE(lp.isProvenOptimal());
  const double root = -lp.getObjValue();
  mip::ConeCuts gen(m.L, params.u_min, params.u_max, o.cone_violation, o.fractional_cone_violation);
  std::vector<double> bounds;
  const mip::RootCutLoop loop = mip::refine_root(lp, gen, kManyPasses, mip::Clock::time_point::max(), nullptr,
                                                 [&](double b) { bounds.push_back(b); });
  const double best = mip_test::hexagon_optimum(o.constraints);
  std::printf("root LP %.6f, %d passes, %d cuts: bound %.6f, enumerated optimum %.6f\n", root, loop.passes, loop.cuts,
              loop.bound, best);
  ASSERT_GT(best, 0.0);
  EXPECT_TRUE(loop.converged);
  EXPECT_FALSE(loop.lp_failed);
  ASSERT_GT(loop.passes, 0);
  EXPECT_EQ(static_cast<int>(bounds.size()), loop.passes);
  EXPECT_EQ(gen.added(), loop.cuts);
  EXPECT_LT(loop.bound, root);  // the cuts tighten the initial outer approximation
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    EXPECT_GE(bounds[i], best * (1.0 - kLpSlack)) << "pass " << i;  // a relaxation: never below the optimum
    if (i > 0) {
      EXPECT_LE(bounds[i], bounds[i - 1] * (1.0 + kLpSlack)) << "pass " << i;
    }
  }
  EXPECT_DOUBLE_EQ(loop.bound, bounds.back());
  // Converged: no cone is violated beyond the fractional tolerance at the final point.
  EXPECT_LE(mip::cone_violation(m.L, lp.getColSolution(), params.u_min, params.u_max), o.fractional_cone_violation);
}

TEST(MipRootCuts, AtAFixedPlacementTheLoopReachesTheExactValue) {
  // Every binary fixed (the quadrotor on its rhombus): the LP point is integral, so the loop cuts
  // with the exact tolerance and its bound is the Program III.3 value of that vehicle.
  MipOptions o = four_dof(mip_test::rhombus(), 4);
  o.fixed_positions = true;
  const ModuleParams params;
  const mip::Model m = model_of(o, params);
  const auto quad = mip_test::quadrotor_modules();
  OsiClpSolverInterface lp;
  mip_test::solve_relaxation(m, lp, &quad);
  mip::ConeCuts gen(m.L, params.u_min, params.u_max, o.cone_violation, o.fractional_cone_violation);
  const mip::RootCutLoop loop = mip::refine_root(lp, gen, kManyPasses, mip::Clock::time_point::max(), nullptr, nullptr);
  const Score exact = score(quad, params, Objective::kTorque, o.constraints);
  ASSERT_TRUE(exact.feasible);
  EXPECT_TRUE(loop.converged);
  EXPECT_NEAR(loop.bound, exact.value, kLpSlack * exact.value);
  EXPECT_LE(mip::cone_violation(m.L, lp.getColSolution(), params.u_min, params.u_max), o.cone_violation);
}

TEST(MipRootCuts, StopsAtItsPassLimitAndOnRequest) {
  const MipOptions o = four_dof(hexagon(), 4);
  const ModuleParams params;
  const mip::Model m = model_of(o, params);
  for (int variant = 0; variant < 2; ++variant) {
    OsiClpSolverInterface lp;
    mip_test::solve_relaxation(m, lp);
    mip::ConeCuts gen(m.L, params.u_min, params.u_max, o.cone_violation, o.fractional_cone_violation);
    int calls = 0;
    const auto stop = [&] { return variant == 1 && calls >= 1; };
    const mip::RootCutLoop loop = mip::refine_root(lp, gen, variant == 0 ? 1 : kManyPasses,
                                                   mip::Clock::time_point::max(), stop, [&](double) { ++calls; });
    EXPECT_EQ(loop.passes, 1) << "variant " << variant;
    EXPECT_FALSE(loop.converged);
  }
}

TEST(MipRootCuts, SolveMipFindsTheSameOptimumWithAndWithoutTheLoop) {
  MipOptions o = four_dof(hexagon(), 4);
  o.time_limit = kNoWallClock;
  o.node_limit = kProofNodes;
  const MipResult with = solve_mip(o);
  o.root_cut_passes = 0;
  const MipResult without = solve_mip(o);
  std::printf("with the loop: %s %.9f, %d passes, %lld nodes; without: %s %.9f, %lld nodes\n", to_string(with.status),
              with.score.value, with.root_cut_passes, with.nodes, to_string(without.status), without.score.value,
              without.nodes);
  ASSERT_EQ(with.status, SolveStatus::kOptimal) << with.message;
  ASSERT_EQ(without.status, SolveStatus::kOptimal) << without.message;
  EXPECT_GT(with.root_cut_passes, 0);
  EXPECT_EQ(without.root_cut_passes, 0);
  EXPECT_NEAR(with.score.value, without.score.value, kLpSlack * without.score.value);
  EXPECT_NEAR(with.root_lp_bound, without.root_lp_bound, kLpSlack * without.root_lp_bound);  // the same LP before the loop
  o.root_cut_passes = -1;
  try {
    (void)solve_mip(o);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "root_cut_passes: must be >= 0 (0 = no root loop)");
  }
}

}  // namespace
}  // namespace dodeca::optimize
