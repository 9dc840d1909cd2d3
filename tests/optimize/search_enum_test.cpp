// Exhaustive enumeration (lattice animals, rotors, spins) and the annealing search validated
// against each other, plus invariances, reproducibility and the outside re-check.

#include <gtest/gtest.h>

#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "dodeca/optimize/search.hpp"

namespace dodeca::optimize {
namespace {

// Two exact routes to the same optimum: enumeration and search score with the same certified
// Lawson bracket (1e-10), so their values agree to that order.
constexpr double kSameOptimum = 1e-8;

/// Up and the first 41.8°-tilted direction: a restricted orientation set that keeps the n = 4
/// enumeration at 161 × 16 × 16 candidates.
std::vector<int> two_rotors() {
  int tilted = -1;
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_group == 1 && tilted < 0) tilted = d.index;
  return {geometry::up_direction(), tilted};
}

TEST(Enumeration, FccAnimalCounts) {
  // Fixed animals of the face-centred cubic lattice (OEIS A007196): 1, 6, 50, 475, 4881.
  const std::array<std::size_t, 5> expected{1, 6, 50, 475, 4881};
  for (int n = 1; n <= 5; ++n) {
    const auto a = lattice_animals(n, false);
    EXPECT_EQ(a.size(), expected[static_cast<std::size_t>(n - 1)]) << n;
    // Modulo the 120° rotation: orbits of size 1 or 3.
    const auto r = lattice_animals(n, true);
    EXPECT_GE(3 * r.size(), a.size());
    EXPECT_LE(r.size(), a.size());
  }
  EXPECT_THROW((void)lattice_animals(9, false), InputError);
}

TEST(Enumeration, RotationReductionKeepsTheOptimum) {
  // Rotors: up and the three 41.8° ones, a set the 120° rotation maps to itself.
  EnumerationOptions o;
  o.modules = 4;
  o.constraints.dof = 4;
  o.constraints.allowed_rotors = {geometry::up_direction()};
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_group == 1) o.constraints.allowed_rotors.push_back(d.index);
  ASSERT_EQ(o.constraints.allowed_rotors.size(), 4u);
  o.reduce_rotation = false;
  const EnumerationResult full = enumerate(o);
  o.reduce_rotation = true;
  const EnumerationResult red = enumerate(o);
  ASSERT_TRUE(full.found && red.found);
  EXPECT_TRUE(red.rotation_reduced);
  EXPECT_LT(red.candidates, full.candidates);
  EXPECT_NEAR(red.score.value, full.score.value, kSameOptimum * full.score.value);
}

TEST(Enumeration, GlobalSpinFlipIsNotASymmetry) {
  // With tilted rotors the drag-torque term ε k_to η has horizontal components that the flip
  // changes while the lever-arm term stays: the torque authority changes.
  const Configuration c = builtin("hexarotor-6dof");
  Constraints k;
  k.wake = false;
  std::vector<ModuleSpec> flipped = c.modules();
  for (auto& m : flipped) m.spin = m.spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
  const Score a = score(c.modules(), c.params(), Objective::kTorque, k);
  const Score b = score(flipped, c.params(), Objective::kTorque, k);
  ASSERT_TRUE(a.feasible && b.feasible);
  EXPECT_GT(std::abs(a.value - b.value), 1e-3 * a.value);
}

TEST(Search, FindsTheEnumeratedOptimumForFourModules) {
  EnumerationOptions e;
  e.modules = 4;
  e.constraints.dof = 4;
  e.constraints.allowed_rotors = two_rotors();
  const EnumerationResult en = enumerate(e);
  ASSERT_TRUE(en.found);
  SearchOptions s;
  s.modules = 4;
  s.constraints = e.constraints;
  s.threads = 2;
  s.iterations = 3000;
  s.seed = 7;
  const SearchResult sr = search(s);
  ASSERT_TRUE(sr.score.feasible);
  EXPECT_NEAR(sr.score.value, en.score.value, kSameOptimum * en.score.value);
}

// The structural constraint (eqs. 40–44, hover load): with the bound at 0.9 of the hover
// deflection of the unconstrained search's vehicle, the search reaches the enumeration's
// constrained optimum. 5 modules, 4DOF, vertical or one 41.8° rotor (5.0 M candidates, ≈ 9 s):
// the free optimum 1.3257 N m has ties deflecting 2.95–3.19 mm, all above the bound; the
// constrained optimum (0.9629 N m) is a different vehicle. The feasible set is sparse, so one short run may end in a
// poorer basin: every run must keep the bound and stay at or below the enumerated optimum (which
// bounds any search), and the best of four seeds must reach it.
TEST(Search, MaxHoverDeflectionMatchesTheEnumeration) {
  SearchOptions s;
  s.modules = 5;
  s.constraints.dof = 4;
  s.constraints.allowed_rotors = two_rotors();
  s.threads = 2;
  s.iterations = 10000;
  s.seed = 1;
  const SearchResult free = search(s);
  ASSERT_TRUE(free.score.feasible) << free.message;
  const Configuration fc = Configuration::create("free", free.best, ModuleParams{});
  s.constraints.max_hover_deflection_m = 0.9 * hover_deflection(fc, summarize(fc).hover_input_pinv);
  EnumerationOptions e;
  e.modules = 5;
  e.constraints = s.constraints;
  const EnumerationResult en = enumerate(e);
  ASSERT_TRUE(en.found);
  EXPECT_LT(en.score.value, free.score.value);
  const Configuration cb = Configuration::create("constrained", en.best, ModuleParams{});
  EXPECT_LE(hover_deflection(cb, summarize(cb).hover_input_pinv), s.constraints.max_hover_deflection_m);
  double best_found = 0.0;
  for (unsigned long long seed = 1; seed <= 4; ++seed) {
    s.seed = seed;
    const SearchResult sr = search(s);
    if (!sr.score.feasible) continue;
    const Configuration c = Configuration::create("found", sr.best, ModuleParams{});
    EXPECT_LE(hover_deflection(c, summarize(c).hover_input_pinv), s.constraints.max_hover_deflection_m);
    EXPECT_LE(sr.score.value, en.score.value * (1.0 + kSameOptimum)) << "seed " << seed;
    best_found = std::max(best_found, sr.score.value);
  }
  EXPECT_NEAR(best_found, en.score.value, kSameOptimum * en.score.value);
}

/// Outside re-check of a search result: valid, the DOF asked for, no wake violation, and the
/// allocation library's Program III.3 (Ipopt) equal to the certified value.
void expect_rechecked(const SearchResult& r, const Constraints& k) {
  const Verification v = verify(r.best, ModuleParams{}, Objective::kTorque, k);
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_EQ(v.dof, k.dof);
  EXPECT_EQ(v.wake_violations, 0);
  EXPECT_NEAR(v.value, r.score.value, 1e-6 * r.score.value);
}

/// Two runs with the same options returned the same vehicle (module by module) and value.
void expect_same_result(const SearchResult& a, const SearchResult& b) {
  ASSERT_EQ(a.best.size(), b.best.size());
  for (std::size_t i = 0; i < a.best.size(); ++i) {
    EXPECT_EQ(a.best[i].lattice, b.best[i].lattice);
    EXPECT_EQ(a.best[i].rotor, b.best[i].rotor);
    EXPECT_EQ(a.best[i].spin, b.best[i].spin);
  }
  EXPECT_EQ(a.score.value, b.score.value);
}

TEST(Search, ReproducibleAndRechecked) {
  SearchOptions s;
  s.modules = 8;
  s.constraints.dof = 6;
  s.threads = 2;
  s.iterations = 800;
  s.seed = 42;
  const SearchResult a = search(s), b = search(s);
  ASSERT_EQ(a.status, SolveStatus::kFeasible) << a.message;
  expect_same_result(a, b);
  expect_rechecked(a, s.constraints);
}

// With the exploration phase active (4 starts of 1000 iterations each) and branch shifts among
// the moves: the same options give the same vehicle, valid (connected, distinct sites, 6DOF,
// wake-free) and re-checked outside the search; without exploration the run differs.
TEST(Search, ExplorationIsReproducibleAndRechecked) {
  SearchOptions s;
  s.modules = 8;
  s.constraints.dof = 6;
  s.iterations = 10000;
  s.explore_starts = 4;
  s.explore_share = 0.4;
  s.seed = 5;
  const SearchResult a = search(s), b = search(s);
  ASSERT_EQ(a.status, SolveStatus::kFeasible) << a.message;
  ASSERT_EQ(a.best.size(), 8u);
  expect_same_result(a, b);
  expect_rechecked(a, s.constraints);
  SearchOptions single = s;
  single.explore_starts = 1;  // no exploration: one start, all iterations in the restarts
  const SearchResult c = search(single);
  ASSERT_EQ(c.status, SolveStatus::kFeasible) << c.message;
  expect_rechecked(c, s.constraints);
  EXPECT_NE(a.evaluations, c.evaluations);  // the phase ran (it grows and repairs extra starts)
}

TEST(Search, LargeVehicleFindsAValidStart) {
  // n = 45: a random multi-layer start has dozens of modules in wakes; the walk re-aims the
  // offending rotors, or restarts flat with vertical rotors and tilts them until 6DOF.
  SearchOptions s;
  s.modules = 45;
  s.constraints.dof = 6;
  s.iterations = 300;
  s.restarts = 2;
  s.seed = 3;
  const SearchResult r = search(s);
  ASSERT_EQ(r.status, SolveStatus::kFeasible) << r.message;
  ASSERT_EQ(r.best.size(), 45u);
  EXPECT_GT(r.score.value, 0.0);
  expect_rechecked(r, s.constraints);
}

TEST(Search, InfeasibleRequests) {
  Constraints k;
  k.dof = 6;
  EXPECT_EQ(infeasibility_reason(3, k, ModuleParams{}), "6DOF needs at least 6 modules (rank M_tt <= n), got 3");
  k.min_authority.push_back({allocation::Subspace::kTz, 1e4});
  EXPECT_EQ(infeasibility_reason(12, k, ModuleParams{}).rfind("minimum authority tz = 10000 exceeds ", 0), 0u);
  SearchOptions s;
  s.threads = 0;
  EXPECT_THROW((void)search(s), InputError);
}

}  // namespace
}  // namespace dodeca::optimize

namespace dodeca::optimize {
namespace {

// The 120° reduction is exact only for rotation-invariant constraints: with the allowed rotors
// {up, one 41.8° rotor} (not mapped to themselves) the enumeration must visit every animal, and
// gives the same optimum as with reduce_rotation = false; with all upward rotors it reduces.
TEST(Enumeration, RotationReductionOnlyForInvariantConstraints) {
  EnumerationOptions e;
  e.modules = 4;
  e.constraints.dof = 4;
  e.constraints.allowed_rotors = two_rotors();
  const EnumerationResult a = enumerate(e);
  EXPECT_FALSE(a.rotation_reduced);
  EnumerationOptions full = e;
  full.reduce_rotation = false;
  const EnumerationResult b = enumerate(full);
  EXPECT_EQ(a.animals, b.animals);
  ASSERT_TRUE(a.found && b.found);
  EXPECT_EQ(a.score.value, b.score.value);
  EXPECT_EQ(a.feasible, b.feasible);
  EnumerationOptions inv;
  inv.modules = 3;
  inv.constraints.dof = 4;  // only checks the reduction flag; rank 4 needs 4 modules
  EXPECT_TRUE(enumerate(inv).rotation_reduced);
  inv.constraints.min_authority.push_back({allocation::Subspace::kTx, 0.1});
  EXPECT_FALSE(enumerate(inv).rotation_reduced);
}

}  // namespace
}  // namespace dodeca::optimize
