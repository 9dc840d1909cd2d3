// Which result a chain of the anytime search continues: each distinct result at most once, the
// best first, only those near the best, and a continuation's result only if it improved.

#include <gtest/gtest.h>

#include "dodeca/geometry/lattice.hpp"
#include "optimize/annealing/continuation_pool.hpp"

namespace dodeca::optimize {
namespace {

using annealing::ContinuationPool;

/// A straight row of `n` modules along one lattice direction, from `origin`, with `rotor` on the first.
std::vector<ModuleSpec> row(int n, LatticePoint origin, int rotor = 0) {
  std::vector<ModuleSpec> m;
  const LatticePoint d = geometry::neighbour_offsets()[0];
  LatticePoint p = origin;
  for (int i = 0; i < n; ++i, p = geometry::operator+(p, d))
    m.push_back({p, i == 0 ? rotor : 0, i % 2 ? Spin::kCW : Spin::kCCW});
  return m;
}

TEST(ContinuationPool, TakesTheBestNotYetContinuedOnceEach) {
  ContinuationPool pool;
  pool.add(row(3, {0, 0, 0}, 1), 10.0);
  pool.add(row(3, {0, 0, 0}, 2), 9.5);
  pool.add(row(3, {0, 0, 0}, 3), 9.9);
  ASSERT_EQ(pool.size(), 3u);
  const auto a = pool.take(10.0), b = pool.take(10.0), c = pool.take(10.0);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(pool.merit(*a), 10.0);
  EXPECT_EQ(pool.merit(*b), 9.9);
  EXPECT_EQ(pool.merit(*c), 9.5);
  EXPECT_FALSE(pool.take(10.0)) << "every result was continued once";
}

TEST(ContinuationPool, SkipsResultsFarBelowTheBest) {
  ContinuationPool pool;
  const double best = 100.0;
  pool.add(row(4, {0, 0, 0}, 1), best * (1.0 - annealing::kContinueWithin) - 1e-9);
  EXPECT_FALSE(pool.take(best));
  pool.add(row(4, {0, 0, 0}, 2), best * (1.0 - annealing::kContinueWithin) + 1e-9);
  EXPECT_TRUE(pool.take(best));
}

TEST(ContinuationPool, NegativeMeritsOfMinimisedObjectivesUseTheSameShare) {
  // merit = −value for minimised objectives: "within 8 % of the best" is below −best·1.08.
  ContinuationPool pool;
  pool.add(row(4, {0, 0, 0}, 1), -1.0 * (1.0 + annealing::kContinueWithin) - 1e-9);
  EXPECT_FALSE(pool.take(-1.0));
  pool.add(row(4, {0, 0, 0}, 2), -1.05);
  EXPECT_TRUE(pool.take(-1.0));
}

TEST(ContinuationPool, TranslatesAreOneResult) {
  ContinuationPool pool;
  pool.add(row(5, {0, 0, 0}), 7.0);
  pool.add(row(5, {2, -1, 3}), 7.0);
  EXPECT_EQ(pool.size(), 1u);
}

TEST(ContinuationPool, AContinuationThatDidNotImproveExhaustsItsStart) {
  ContinuationPool pool;
  pool.add(row(4, {0, 0, 0}, 1), 50.0);
  const auto k = pool.take(50.0);
  ASSERT_TRUE(k);
  pool.add_continued(pool.merit(*k), row(4, {0, 0, 0}, 2), 50.0 * (1.0 + annealing::kContinueMinGain / 2));
  EXPECT_EQ(pool.size(), 1u);
  EXPECT_FALSE(pool.take(50.0));
  pool.add_continued(50.0, row(4, {0, 0, 0}, 3), 50.0 * (1.0 + 2 * annealing::kContinueMinGain));
  ASSERT_EQ(pool.size(), 2u);
  const auto next = pool.take(50.0);
  ASSERT_TRUE(next);
  EXPECT_EQ(pool.config(*next), row(4, {0, 0, 0}, 3));
}

TEST(ContinuationPool, HoldsAtMostItsCapacityKeepingTheBest) {
  ContinuationPool pool;
  const std::size_t n = annealing::kContinuePoolCapacity + 10;
  for (std::size_t i = 0; i < n; ++i)  // distinct: the first module's rotor and the row's length
    pool.add(row(2 + static_cast<int>(i / 16), {0, 0, 0}, static_cast<int>(i % 16)), static_cast<double>(i));
  ASSERT_EQ(pool.size(), annealing::kContinuePoolCapacity);
  for (std::size_t i = 0; i < pool.size(); ++i) EXPECT_GE(pool.merit(i), 10.0) << "a worse result was kept";
  pool.add(row(40, {0, 0, 0}), 5.0);  // worse than all held: not added
  EXPECT_EQ(pool.size(), annealing::kContinuePoolCapacity);
  const auto k = pool.take(static_cast<double>(n - 1));
  ASSERT_TRUE(k);
  EXPECT_EQ(pool.merit(*k), static_cast<double>(n - 1));
}

TEST(ContinuationPool, ImproveReplacesTheEntryAndKeepsItsFlag) {
  ContinuationPool pool;
  pool.add(row(4, {0, 0, 0}, 1), 20.0);
  ASSERT_TRUE(pool.take(20.0));
  pool.improve(row(4, {1, 1, 0}, 1), row(4, {0, 0, 0}, 4), 21.0);  // a translate of the held entry
  ASSERT_EQ(pool.size(), 1u);
  EXPECT_EQ(pool.merit(0), 21.0);
  EXPECT_EQ(pool.config(0), row(4, {0, 0, 0}, 4));
  EXPECT_FALSE(pool.take(21.0)) << "the polished entry was already continued";
  pool.improve(row(4, {0, 0, 0}, 9), row(4, {0, 0, 0}, 8), 22.0);  // not held: added
  EXPECT_EQ(pool.size(), 2u);
  EXPECT_TRUE(pool.take(22.0));
}

}  // namespace
}  // namespace dodeca::optimize
