// The bound over every animal (optimize/all_animals_bound.hpp): its two facts about arms checked on
// every animal up to 6 modules and shown tight, and the bound (by directions, by any allocation row,
// by the minimised row) never below a scored candidate, a proven optimum or the best known
// 12-module vehicle.

#include <gtest/gtest.h>

#include <array>
#include <random>

#include "dodeca/config/builtins.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/optimize/certify.hpp"
#include "dodeca/optimize/lattice_animals.hpp"
#include "optimize/all_animals_bound.hpp"
#include "certify_cases.hpp"

namespace dodeca::optimize {
namespace {

/// Rounding of the arm sums (metres, a few dozen terms).
constexpr double kArmRounding = 1e-12;

std::vector<double> arms(const std::vector<LatticePoint>& pts, const ModuleParams& params) {
  Vector3 c = Vector3::Zero();
  for (const auto& p : pts) c += geometry::lattice_to_body(p) * params.inradius_m;
  c /= static_cast<double>(pts.size());
  std::vector<double> r;
  for (const auto& p : pts) r.push_back((geometry::lattice_to_body(p) * params.inradius_m - c).norm());
  return r;
}

TEST(AllAnimalsBound, ArmsOfEveryAnimalStayWithinTheirBoundsWhichTheStraightArmReaches) {
  const ModuleParams params;
  for (int n = 1; n <= 6; ++n) {
    const double arm = detail::largest_arm(n, params), sum = detail::largest_arm_sum(n, params);
    double most = 0.0, most_sum = 0.0;
    for_each_lattice_animal(n, false, [&](const std::vector<LatticePoint>& a) {
      const std::vector<double> r = arms(a, params);
      double s = 0.0;
      for (double x : r) {
        most = std::max(most, x);
        s += x;
      }
      most_sum = std::max(most_sum, s);
      return true;
    });
    EXPECT_LE(most, arm + kArmRounding) << n;
    EXPECT_LE(most_sum, sum + kArmRounding) << n;
    // The straight arm of n modules: its end modules reach the largest arm exactly.
    std::vector<LatticePoint> straight;
    for (int i = 0; i < n; ++i) straight.push_back({i, i, 0});
    EXPECT_NEAR(arms(straight, params).front(), arm, kArmRounding) << n;
    EXPECT_NEAR(most, arm, kArmRounding) << n;
  }
}

using test_cases::random_modules;

TEST(AllAnimalsBound, NeverBelowAScoredCandidate) {
  const ModuleParams params;
  const auto& up = upward_rotors();
  std::mt19937 rng(11);
  for (Objective objective : {Objective::kTorque, Objective::kThrust})
    for (int n : {6, 8, 12}) {
      const double bound = detail::all_animals_bound(n, objective, params, up);
      int feasible = 0;
      for (int trial = 0; trial < 3000 && feasible < 25; ++trial) {
        Constraints k;
        k.wake = false;
        k.dof = 6;  // full rank: t^h is in range, and random rotors often hover
        const Score s = score(random_modules(n, rng), params, objective, k);
        if (!s.feasible) continue;
        ++feasible;
        EXPECT_GE(bound, s.value) << n << " " << to_string(objective);
      }
      EXPECT_GE(feasible, 10) << n << " " << to_string(objective);
    }
}

TEST(AllAnimalsBound, AnyAllocationRowBoundsEveryScoredCandidate) {
  // The row version holds for every row, not only for the minimiser's: random rows (the S block's
  // trace set to 1) against random 6DOF candidates of 6, 8 and 12 modules, torque and thrust.
  const ModuleParams params;
  const auto& up = upward_rotors();
  std::mt19937 rng(17);
  std::normal_distribution<double> g;
  for (Objective objective : {Objective::kTorque, Objective::kThrust})
    for (int n : {6, 8, 12}) {
      const int off = objective == Objective::kThrust ? 0 : 3;
      std::vector<double> bounds;
      for (int k = 0; k < 20; ++k) {
        std::array<double, detail::kAllocationRowVariables> x;
        for (double& v : x) v = 0.2 * g(rng);
        const detail::AllocationRow row = detail::allocation_row_from(x.data(), off);
        bounds.push_back(detail::all_animals_row_bound(n, objective, params, up, row));
      }
      const double optimised = detail::all_animals_rows_bound(n, objective, params, up);
      int feasible = 0;
      for (int trial = 0; trial < 3000 && feasible < 15; ++trial) {
        Constraints k;
        k.wake = false;
        const Score s = score(random_modules(n, rng), params, objective, k);
        if (!s.feasible) continue;
        ++feasible;
        for (double b : bounds) EXPECT_GE(b, s.value) << n << " " << to_string(objective);
        EXPECT_GE(optimised, s.value) << n << " " << to_string(objective);
      }
      EXPECT_GE(feasible, 8) << n << " " << to_string(objective);
    }
}

TEST(AllAnimalsBound, RowsAboveTheOptimaAndTighterThanTheDirections) {
  const ModuleParams params;
  for (const char* name : {"omni-6", "omni-12"}) {
    const std::vector<ModuleSpec> m = builtin(name).modules();
    const int n = static_cast<int>(m.size());
    const Score s = score(m, params, Objective::kTorque, {}, {});
    ASSERT_TRUE(s.feasible) << name;
    const double rows = detail::all_animals_rows_bound(n, Objective::kTorque, params, upward_rotors());
    const double dirs = detail::all_animals_bound(n, Objective::kTorque, params, upward_rotors());
    EXPECT_GE(rows, s.value) << name;
    // One allocation row for all of S instead of arms turned for each direction separately.
    EXPECT_LT(rows, dirs / 2.0) << name;
    RecordProperty(std::string(name) + "_rows_bound_over_value", std::to_string(rows / s.value));
  }
}

TEST(AllAnimalsBound, AboveTheProvenAndTheBestKnownOptima) {
  const ModuleParams params;
  // The proven 4-module 4DOF optimum (the branch and bound, equal to the enumeration in certify_test).
  CertifyOptions o;
  o.modules = 4;
  o.constraints.dof = 4;
  const CertifyResult four = certify(o);
  ASSERT_EQ(four.status, SolveStatus::kOptimal);
  EXPECT_GE(detail::all_animals_bound(4, Objective::kTorque, params, upward_rotors()), four.bound);
  // omni-6 (the proven 6-module optimum) and omni-12 (the best known 12-module vehicle).
  for (const char* name : {"omni-6", "omni-12"}) {
    const std::vector<ModuleSpec> m = builtin(name).modules();
    const Score s = score(m, params, Objective::kTorque, {}, {});
    ASSERT_TRUE(s.feasible) << name;
    const double bound = detail::all_animals_bound(static_cast<int>(m.size()), Objective::kTorque, params, upward_rotors());
    EXPECT_GE(bound, s.value) << name;
    RecordProperty(std::string(name) + "_bound_over_value", std::to_string(bound / s.value));
  }
}

}  // namespace
}  // namespace dodeca::optimize
