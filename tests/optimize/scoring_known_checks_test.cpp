// The checks a caller can skip (KnownChecks) and the wake queries the search shares between the
// candidates of one move: each against the full check it replaces.
#include <gtest/gtest.h>

#include <optional>
#include <random>

#include "dodeca/config/builtins.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/optimize/search.hpp"

namespace dodeca::optimize {
namespace {

/// The first pair of `pairs` whose source (second index) `keep` accepts, or nothing.
template <class Keep>
std::optional<std::array<int, 2>> first_of(const std::vector<std::array<int, 2>>& pairs, const Keep& keep) {
  for (const auto& pr : pairs)
    if (keep(pr[1])) return pr;
  return std::nullopt;
}

TEST(KnownChecks, WakeQueriesSplitTheWakePairs) {
  // Random 12-module animals with random upward rotors (all have wake pairs) and omni-12 (none):
  // the first pair overall, without one source and from one source are the first pairs of the
  // full list that `wake_violations` gives with that filter.
  const ModuleParams params;
  const auto& up = upward_rotors();
  std::mt19937_64 g(11);
  int with_pairs = 0, without = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<ModuleSpec> m = builtin("omni-12").modules();
    if (trial > 0) {
      m.clear();
      for (const auto& p : random_animal(12, g(), trial % 3 == 0 ? 1 : 0))
        m.push_back({p, up[g() % up.size()], g() % 2 == 0 ? Spin::kCW : Spin::kCCW});
    }
    const auto all = wake_violations(m, params, kWakeDiscRadius);
    (all.empty() ? without : with_pairs) += 1;
    EXPECT_EQ(first_wake_violation(m, params, kWakeDiscRadius), first_of(all, [](int) { return true; }));
    for (int k = 0; k < 12; ++k) {
      EXPECT_EQ(first_wake_violation(m, params, kWakeDiscRadius, k), first_of(all, [k](int y) { return y != k; }));
      EXPECT_EQ(first_wake_violation_from(m, params, kWakeDiscRadius, k),
                first_of(all, [k](int y) { return y == k; }));
    }
  }
  EXPECT_GT(with_pairs, 10);
  EXPECT_EQ(without, 1);
}

void expect_same(const Score& known, const Score& full, const std::string& what) {
  EXPECT_EQ(known.feasible, full.feasible) << what << ": " << full.reason;
  EXPECT_EQ(known.dof, full.dof) << what;
  EXPECT_EQ(known.value, full.value) << what;
}

TEST(KnownChecks, MovesOfAFeasibleVehicleScoreAsWithEveryCheck) {
  // Every rotor change, spin change and swap of omni-12 (feasible with the wake on; many of the
  // rotor changes put a neighbour in the changed module's wake): the score with the move's known
  // checks equals the score with every check, the reason of a rotor change's wake pair included.
  const Configuration c = builtin("omni-12");
  const Constraints k;  // 6DOF, wake exclusion, the upward rotors
  ASSERT_TRUE(score(c.modules(), c.params(), Objective::kTorque, k).feasible);
  const int n = static_cast<int>(c.size());
  int wake_rejected = 0, feasible = 0;
  for (int i = 0; i < n; ++i) {
    for (int a : upward_rotors()) {
      std::vector<ModuleSpec> m = c.modules();
      m[static_cast<std::size_t>(i)].rotor = a;
      const Score full = score(m, c.params(), Objective::kTorque, k);
      LawsonHint h;
      const Score known = score(m, c.params(), Objective::kTorque, k, ScoreOptions{}, &h, {true, {i, -1}});
      expect_same(known, full, "rotor " + std::to_string(i) + " -> " + std::to_string(a));
      EXPECT_EQ(known.reason, full.reason);
      wake_rejected += full.reason.find("wake") != std::string::npos;
      feasible += full.feasible;
    }
    std::vector<ModuleSpec> m = c.modules();
    m[static_cast<std::size_t>(i)].spin = m[static_cast<std::size_t>(i)].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
    LawsonHint h;
    expect_same(score(m, c.params(), Objective::kTorque, k, ScoreOptions{}, &h, {true, {-1, -1}}),
                score(m, c.params(), Objective::kTorque, k), "spin " + std::to_string(i));
    for (int j = i + 1; j < n; ++j) {
      std::vector<ModuleSpec> s = c.modules();
      std::swap(s[static_cast<std::size_t>(i)].rotor, s[static_cast<std::size_t>(j)].rotor);
      std::swap(s[static_cast<std::size_t>(i)].spin, s[static_cast<std::size_t>(j)].spin);
      LawsonHint hs;
      expect_same(score(s, c.params(), Objective::kTorque, k, ScoreOptions{}, &hs, {true, {i, j}}),
                  score(s, c.params(), Objective::kTorque, k),
                  "swap " + std::to_string(i) + " " + std::to_string(j));
    }
  }
  EXPECT_GT(wake_rejected, 5);
  EXPECT_GT(feasible, 20);
}

TEST(KnownChecks, ShapeErrorNamesTheFirstDuplicateAtAnySize) {
  // Pairwise below 64 modules, an ordered set above: the same module is named.
  for (int n : {5, 80}) {
    std::vector<ModuleSpec> m;
    for (const auto& p : random_animal(n, 3)) m.push_back({p, upward_rotors().front(), Spin::kCW});
    EXPECT_EQ(shape_error(m, Constraints{}), "");
    m[static_cast<std::size_t>(n - 2)].lattice = m[1].lattice;
    m[static_cast<std::size_t>(n - 1)].lattice = m[0].lattice;
    EXPECT_EQ(shape_error(m, Constraints{}), "module " + std::to_string(n - 2) + ": duplicate position") << n;
  }
}

}  // namespace
}  // namespace dodeca::optimize
