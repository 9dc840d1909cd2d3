// The allocation rows of the certified bound (optimize/allocation_bound.hpp): the support-function
// bound as a special row (an identity), never below the Program III.3 value of a scored candidate,
// close to it at n = rank, never below any completion of a node with open choices (brute force),
// and below zero where no hover is attainable.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/tolerances.hpp"
#include "optimize/allocation_bound.hpp"
#include "optimize/candidate_model.hpp"
#include "certify_cases.hpp"

namespace dodeca::optimize {
namespace {

using detail::AllocationBoxes;
using detail::AllocationRow;
using Vector6 = detail::Vector6d;
using test_cases::random_animal;

/// Rounding of a row's terms against the closed forms they are compared with (N m).
constexpr double kTermRounding = 1e-12;
/// The scores are certified to 1e-10 (Lawson bracket); the rows add their slack for the hover residual.
constexpr double kBelowValue = 1e-8;
/// What the rows of complete 6-module candidates must reach, as a median over the candidates of
/// row / value − 1: the optimiser is L-BFGS on a smoothing within a fixed budget, not an exact
/// solver, so single rows can end well above (measured: median 0.04).
constexpr double kMedianRowAtRank = 0.15;

struct Candidate {
  std::vector<ModuleSpec> modules;
  std::vector<Vector6> columns;  // the scoring's own M_tt columns
  AllocationBoxes box;
  Score score;
};

/// A random candidate of n modules on a random animal, scored 6DOF torque without the wake model;
/// nothing when it is infeasible.
std::optional<Candidate> random_candidate(int n, std::mt19937& rng, Objective objective = Objective::kTorque) {
  Candidate c;
  c.modules = test_cases::random_modules(n, rng);
  Constraints k;
  k.wake = false;
  c.score = score(c.modules, {}, objective, k);
  if (!c.score.feasible) return std::nullopt;
  const allocation::AllocationProblem ap = detail::candidate_problem(c.modules, {});
  for (Eigen::Index i = 0; i < ap.M_tt.cols(); ++i) c.columns.push_back(ap.M_tt.col(i));
  c.box = {objective == Objective::kThrust ? 0 : 3, ap.t_h, ap.u_min, ap.u_max};
  return c;
}

std::vector<std::vector<Vector6>> singletons(const std::vector<Vector6>& columns) {
  std::vector<std::vector<Vector6>> out;
  for (const auto& m : columns) out.push_back({m});
  return out;
}

TEST(AllocationBound, RowOfADirectionIsTheSupportFunctionBound) {
  // D = d wᵀ with w = d_S/‖d_S‖² (trace 1) and ν = −d: each term is max(u_min⟨d,m⟩, u_max⟨d,m⟩)·‖w‖
  // and the constant −⟨d, t^h⟩, the terms of certify.hpp's direction bound (‖w‖ = 1 for ‖d_S‖ = 1).
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  AllocationBoxes box{3, Wrench::Zero(), 0.1, 7.5};
  box.t_h(kFz) = 40.0;
  for (int trial = 0; trial < 200; ++trial) {
    Vector6 d;
    for (int k = 0; k < 6; ++k) d(k) = g(rng);
    d /= d.segment<3>(3).norm();
    AllocationRow row;
    row.D = d * d.segment<3>(3).transpose();
    row.nu = -d;
    Vector6 m;
    for (int k = 0; k < 6; ++k) m(k) = g(rng);
    const double a = d.dot(m);
    EXPECT_NEAR(detail::allocation_term(row, m, box), std::max(box.u_min * a, box.u_max * a), kTermRounding);
    const double slack = d.norm() * tol::kLpFeasibility * box.t_h.norm();
    EXPECT_NEAR(detail::allocation_constant(row, box), -d.dot(box.t_h) + slack, kTermRounding);
  }
}

TEST(AllocationBound, NeverBelowTheValueAndCloseToItAtRank) {
  std::mt19937 rng(5);
  for (Objective objective : {Objective::kTorque, Objective::kThrust})
    for (int n : {6, 7, 9}) {
      int feasible = 0;
      std::vector<double> excess;
      for (int trial = 0; trial < 4000 && feasible < 20; ++trial) {
        const auto c = random_candidate(n, rng, objective);
        if (!c) continue;
        ++feasible;
        const auto r = detail::best_allocation_row(singletons(c->columns), c->box, nullptr, -1e300,
                                                   detail::kAllocationNodeRowEvaluations);
        ASSERT_TRUE(r) << n;
        EXPECT_GE(r->bound, c->score.value * (1.0 - kBelowValue)) << n << " " << to_string(objective);
        excess.push_back(r->bound / c->score.value - 1.0);
      }
      EXPECT_GE(feasible, 10) << n << " " << to_string(objective);
      if (n != 6 || excess.empty()) continue;
      // The hover input is unique at rank: the best row is the value, and the rows get near it.
      std::nth_element(excess.begin(), excess.begin() + static_cast<std::ptrdiff_t>(excess.size() / 2), excess.end());
      const double median = excess[excess.size() / 2];
      EXPECT_LE(median, kMedianRowAtRank) << to_string(objective);
      RecordProperty(std::string("median_row_over_value_at_rank_") + to_string(objective), std::to_string(median));
    }
}

TEST(AllocationBound, AnOpenNodeBoundsEveryCompletion) {
  // Seven modules, each with its own rotor and a second one (both spins of neither fixed): the row
  // of the node with 4 columns per module is at least every one of the 4⁷ completions' values.
  std::mt19937 rng(9);
  const auto& up = upward_rotors();
  int nodes = 0;
  for (int trial = 0; trial < 200 && nodes < 3; ++trial) {
    const auto c = random_candidate(7, rng);
    if (!c) continue;
    std::vector<std::vector<ModuleSpec>> options(7);
    for (std::size_t i = 0; i < 7; ++i) {
      const ModuleSpec& s = c->modules[i];
      const int other = up[(static_cast<std::size_t>(rng()) % (up.size() - 1) + 1 + static_cast<std::size_t>(
                                std::find(up.begin(), up.end(), s.rotor) - up.begin())) % up.size()];
      for (int rotor : {s.rotor, other})
        for (Spin spin : {Spin::kCW, Spin::kCCW}) options[i].push_back({s.lattice, rotor, spin});
    }
    // The columns of every option, from the scoring's matrix of a candidate holding it.
    std::vector<std::vector<Vector6>> columns(7);
    for (int pick = 0; pick < 4; ++pick) {
      std::vector<ModuleSpec> m(7);
      for (std::size_t i = 0; i < 7; ++i) m[i] = options[i][static_cast<std::size_t>(pick)];
      const allocation::AllocationProblem ap = detail::candidate_problem(m, {});
      for (std::size_t i = 0; i < 7; ++i) columns[i].push_back(ap.M_tt.col(static_cast<Eigen::Index>(i)));
    }
    const auto r = detail::best_allocation_row(columns, c->box);
    ASSERT_TRUE(r);
    double best = -1.0;
    Constraints k;
    k.wake = false;
    for (int code = 0; code < (1 << 14); ++code) {
      std::vector<ModuleSpec> m(7);
      for (std::size_t i = 0; i < 7; ++i) m[i] = options[i][static_cast<std::size_t>((code >> (2 * i)) & 3)];
      const Score s = score(m, {}, Objective::kTorque, k);
      if (s.feasible) best = std::max(best, s.value);
    }
    ASSERT_GT(best, 0.0);
    EXPECT_GE(r->bound, best * (1.0 - kBelowValue));
    ++nodes;
  }
  EXPECT_EQ(nodes, 3);
}

TEST(AllocationBound, UnattainableHoverGoesBelowZero) {
  // Every rotor blowing down: no u ≥ u_min lifts the weight, and the rows prove it (ν along the
  // vertical makes every term vanish while ⟨ν, t^h⟩ falls without end).
  std::mt19937 rng(13);
  std::vector<ModuleSpec> m;
  for (const auto& p : random_animal(7, rng)) m.push_back({p, geometry::down_direction(), Spin::kCW});
  const allocation::AllocationProblem ap = detail::candidate_problem(m, {});
  std::vector<Vector6> cols;
  for (Eigen::Index i = 0; i < ap.M_tt.cols(); ++i) cols.push_back(ap.M_tt.col(i));
  const auto r = detail::best_allocation_row(singletons(cols), {3, ap.t_h, ap.u_min, ap.u_max}, nullptr, 0.0);
  ASSERT_TRUE(r);
  EXPECT_LT(r->bound, 0.0);
}

}  // namespace
}  // namespace dodeca::optimize
