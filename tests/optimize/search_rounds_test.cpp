// The anytime search: rounds of chains (fresh starts and restarts from the incumbent), the
// time limit as the budget, and the island exchange protocol (in-process, without MPI).

#include <gtest/gtest.h>

#include <cmath>

#include "dodeca/optimize/search.hpp"
#include "dodeca/status.hpp"

namespace dodeca::optimize {
namespace {

/// Merits are compared at the chains' tolerance; a value can only rise by rounds.
constexpr double kNoWorse = 1e-12;

SearchOptions six_modules() {
  SearchOptions s;
  s.modules = 6;
  s.constraints.dof = 6;
  s.threads = 2;
  s.iterations = 1500;
  s.seed = 7;
  return s;
}

TEST(SearchRounds, MoreRoundsAreNeverWorseAndReproducible) {
  // Round 0 of a 3-round run is the 1-round run (same seeds); later rounds only replace the
  // incumbent by better ones, and the same options give the same vehicle.
  SearchOptions s = six_modules();
  const SearchResult one = search(s);
  s.rounds = 3;
  const SearchResult a = search(s), b = search(s);
  ASSERT_EQ(one.status, SolveStatus::kFeasible) << one.message;
  ASSERT_EQ(a.status, SolveStatus::kFeasible) << a.message;
  EXPECT_EQ(one.rounds, 1);
  EXPECT_EQ(a.rounds, 3);
  EXPECT_GE(a.score.value, one.score.value * (1.0 - kNoWorse));
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.score.value, b.score.value);
  EXPECT_GT(a.evaluations, one.evaluations);
  EXPECT_LE(a.time_to_best, a.seconds);
}

TEST(SearchRounds, AnytimeSearchEndsAtTheTimeLimitWithItsIncumbent) {
  // rounds = 0: rounds until the time limit, which is then the normal end (status limit). Only
  // what holds at any machine speed is checked: it ends, with a valid vehicle found in time.
  SearchOptions s;
  s.modules = 4;
  s.constraints.dof = 4;
  s.threads = 1;
  s.iterations = 500;
  s.rounds = 0;
  s.time_limit = 2.0;
  const SearchResult r = search(s);
  ASSERT_FALSE(r.best.empty()) << r.message;
  EXPECT_EQ(r.status, SolveStatus::kLimit) << r.message;
  EXPECT_NE(r.message.find("time limit reached (the budget of the anytime search, "), std::string::npos) << r.message;
  EXPECT_GE(r.rounds, 1);
  EXPECT_GE(r.seconds, s.time_limit);
  EXPECT_LE(r.time_to_best, r.seconds);
  s.time_limit = 0.0;  // no budget at all
  EXPECT_EQ(s.validate(), "--rounds 0 (until the time limit) needs --time-limit > 0");
  s.rounds = -1;
  EXPECT_EQ(s.validate(), "--rounds: expected >= 0 (0: until --time-limit), got -1");
}

TEST(SearchRounds, TheExchangeIsCalledAfterEveryRoundAndItsIncumbentAdopted) {
  // A stand-in for the other islands: the first exchange hands over a better vehicle (the
  // result of a longer search), the third asks to stop. The search continues from the handed
  // over vehicle and stops after round 3 of 10.
  SearchOptions longer = six_modules();
  longer.iterations = 20000;
  const SearchResult good = search(longer);
  ASSERT_FALSE(good.best.empty()) << good.message;
  SearchOptions s = six_modules();
  s.iterations = 200;
  s.rounds = 10;
  int calls = 0;
  double handed_merit = 0.0;
  s.exchange = [&](Incumbent& inc, bool stop) {
    EXPECT_FALSE(stop);
    EXPECT_TRUE(inc.found);
    ++calls;
    if (calls == 1 && inc.merit < good.score.merit) {
      inc.best = good.best;
      inc.merit = good.score.merit;
      handed_merit = good.score.merit;
    }
    return calls == 3;
  };
  const SearchResult r = search(s);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(r.rounds, 3);
  ASSERT_FALSE(r.best.empty());
  EXPECT_GE(r.score.merit, handed_merit * (1.0 - 1e-6));  // re-scored at the tight tolerance
  EXPECT_GE(r.score.merit, good.score.merit * (1.0 - 1e-6));
}

}  // namespace
}  // namespace dodeca::optimize
