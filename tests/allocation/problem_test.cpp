// prepare() in either basis of range(M_tt), and try_prepare against prepare: the basis must not
// change what the programs compute, and a failure must be the same failure as a value or thrown.
#include <gtest/gtest.h>

#include <cmath>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/lawson.hpp"
#include "dodeca/allocation/programs.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/status.hpp"
#include "test_helpers.hpp"

namespace dodeca::allocation {
namespace {

/// Relative agreement of two tight Lawson solves (testing::tight_lawson).
constexpr double kAgreement = 1e-7;

std::vector<AllocationProblem> full_rank_problems() {
  std::vector<AllocationProblem> v{testing::synthetic_problem(8, 3), testing::synthetic_problem(12, 5),
                                   testing::synthetic_problem(30, 11)};
  for (const char* name : {"omni-12", "omni-6", "hexarotor-6dof"}) v.push_back(make_problem(builtin(name)));
  return v;
}

TEST(Prepare, EitherBasisGivesTheSameProblem) {
  for (const AllocationProblem& ap : full_rank_problems()) {
    const PreparedProblem s = prepare(ap, RangeBasis::kSingularVectors);
    const PreparedProblem f = prepare(ap, RangeBasis::kAnyWhenFullRank);
    ASSERT_EQ(s.rank, 6);
    ASSERT_EQ(f.rank, 6);
    EXPECT_EQ(f.K, Matrix6::Identity());  // the Cholesky route answered
    EXPECT_LT((s.H - f.H).norm(), 1e-12);
    EXPECT_LT((s.u_h - f.u_h).norm(), 1e-12 * s.u_h.norm());
    EXPECT_LT((s.margin - f.margin).cwiseAbs().maxCoeff(), 1e-12);
    // The Cholesky route hands the Lawson iteration (M Mᵀ)⁻¹; the SVD route nothing.
    EXPECT_EQ(s.range_gram_inverse.size(), 0);
    ASSERT_EQ(f.range_gram_inverse.rows(), 6);
    const Matrix6 G = f.M_tt * f.M_tt.transpose();
    EXPECT_LT((Matrix6(f.range_gram_inverse) * G - Matrix6::Identity()).norm(), 1e-10);
    // σ_max exact on one route, its bound √tr(M Mᵀ) ≤ √6 σ_max on the other.
    EXPECT_GE(f.sigma_max, s.sigma_max * (1 - 1e-15));
    EXPECT_LE(f.sigma_max, std::sqrt(6.0) * s.sigma_max);
    for (const Matrix6& Q : {Matrix6(Matrix6::Identity()), subspace_projector(Subspace::kTorque3d)}) {
      const MinimaxResult a = minimax_ellipse(s, Q, testing::tight_lawson());
      const MinimaxResult b = minimax_ellipse(f, Q, testing::tight_lawson());
      PreparedProblem f_without = f;  // the same basis, the iteration factoring M Mᵀ itself
      f_without.range_gram_inverse.resize(0, 0);
      const MinimaxResult c = minimax_ellipse(f_without, Q, testing::tight_lawson());
      ASSERT_TRUE(a.converged && b.converged && c.converged);
      EXPECT_NEAR(a.radius, b.radius, kAgreement * a.radius);
      EXPECT_NEAR(c.radius, b.radius, kAgreement * a.radius);
      EXPECT_LT((f.M_tt * b.C - f.H).cwiseAbs().maxCoeff(), 1e-9);  // Fact III.1 in the new basis
    }
  }
}

TEST(Prepare, IpoptScaledByTheBoundAgrees) {
  // The programs scale M_tt by sigma_max; the bound of the Cholesky route is another scale of the
  // same program, so Ipopt must find the same radius.
  ProgramOptions o;
  o.solver = Backend::kIpopt;
  for (const AllocationProblem& ap : {testing::synthetic_problem(12, 5), make_problem(builtin("omni-12"))}) {
    const ProgramResult a = largest_ellipse(prepare(ap), subspace_projector(Subspace::kTorque3d), o);
    const ProgramResult b =
        largest_ellipse(prepare(ap, RangeBasis::kAnyWhenFullRank), subspace_projector(Subspace::kTorque3d), o);
    ASSERT_EQ(a.status, SolveStatus::kOptimal) << a.solver_status;
    ASSERT_EQ(b.status, SolveStatus::kOptimal) << b.solver_status;
    EXPECT_NEAR(a.radius, b.radius, 1e-6 * a.radius);
  }
}

TEST(Prepare, RankDeficientVehiclesKeepTheSingularVectors) {
  for (const char* name : {"quadrotor", "hexarotor", "array-4x4", "tetra-deca"}) {
    const AllocationProblem ap = make_problem(builtin(name));
    const PreparedProblem s = prepare(ap);
    const PreparedProblem f = prepare(ap, RangeBasis::kAnyWhenFullRank);
    EXPECT_EQ(s.rank, 4) << name;
    EXPECT_EQ(f.rank, s.rank) << name;
    EXPECT_EQ(f.K, s.K) << name;
    EXPECT_EQ(f.sigma_max, s.sigma_max) << name;
  }
}

/// try_prepare's error against prepare's exception: the same message, the same kind.
void expect_same_failure(const AllocationProblem& ap, bool infeasible, const std::string& contains) {
  for (RangeBasis basis : {RangeBasis::kSingularVectors, RangeBasis::kAnyWhenFullRank}) {
    PreparedProblem p;
    const std::optional<PrepareError> e = try_prepare(ap, p, basis);
    ASSERT_TRUE(e.has_value()) << contains;
    EXPECT_EQ(e->infeasible, infeasible) << e->message;
    EXPECT_NE(e->message.find(contains), std::string::npos) << e->message;
    try {
      (void)prepare(ap, basis);
      ADD_FAILURE() << "prepare did not throw: " << contains;
    } catch (const InfeasibleError& x) {
      EXPECT_TRUE(infeasible) << x.what();
      EXPECT_EQ(e->message, x.what());
    } catch (const InputError& x) {
      EXPECT_FALSE(infeasible) << x.what();
      EXPECT_EQ(e->message, x.what());
    }
  }
}

TEST(Prepare, TryPrepareReportsWhatPrepareThrows) {
  const AllocationProblem ok = make_problem(builtin("omni-12"));
  PreparedProblem p;
  EXPECT_FALSE(try_prepare(ok, p).has_value());
  EXPECT_EQ(p.rank, 6);

  AllocationProblem box = ok;
  box.u_min = 1.0;
  expect_same_failure(box, false, "module.u_min/u_max");

  AllocationProblem empty = ok;
  empty.M_tt.resize(6, 0);
  expect_same_failure(empty, false, "no columns");

  AllocationProblem wrong_size = ok;
  wrong_size.u_h = VectorX::Constant(5, 0.5);
  expect_same_failure(wrong_size, false, "hover_input: expected 12 entries");

  // Rotors of a twentieth of their thrust: the minimum-norm hover input leaves the box.
  AllocationProblem weak = ok;
  weak.u_max = 0.05;
  expect_same_failure(weak, true, "is on or outside the input box");

  // A one-layer quadrotor (4 DOF, no lateral force) asked to hover with a sideways force.
  AllocationProblem sideways = make_problem(builtin("quadrotor"));
  sideways.t_h(0) += 1.0;
  expect_same_failure(sideways, true, "not in range(M_tt)");
}

}  // namespace
}  // namespace dodeca::allocation
