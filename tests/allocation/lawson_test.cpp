// The Lawson iteration's two ways of solving its weighted least squares: the Cholesky factor of
// the r × r normal matrix while its conditioning bound allows, the QR of the n × r weighted
// matrix otherwise. Whichever an iteration takes, the bracket must contain the optimum Ipopt
// finds, and starts that send every iteration down one route or the other must agree.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/lawson.hpp"
#include "dodeca/allocation/programs.hpp"
#include "test_helpers.hpp"

namespace dodeca::allocation {
namespace {

/// Relative agreement of two certified brackets converged to testing::kTightGap, and with Ipopt (tol 1e-10).
constexpr double kAgreement = 1e-7;

ProgramOptions ipopt() {
  ProgramOptions o;
  o.solver = Backend::kIpopt;
  return o;
}

TEST(Lawson, BothRoutesOfATightSolveAgreeWithIpoptFromTwoStarts) {
  // A tight solve starts on the Cholesky route and moves to the QR route once the weights of the
  // inactive modules have fallen far enough (cond(P)² · max w / min w > 1e8); a warm start (its
  // weights floored at 1e-3 of the largest) takes another path. Both brackets must contain
  // Ipopt's optimum: a lower bound computed wrongly on either route would stay in the bracket.
  // (Synthetic vehicles whose tight solves take both routes; many, omni-12 among them, converge
  // before the weights spread that far.)
  for (int n : {10, 14}) {
    const PreparedProblem p = prepare(testing::synthetic_problem(n, 4));
    for (const Matrix6& Q : {Matrix6(Matrix6::Identity()), subspace_projector(Subspace::kTorque3d)}) {
      const MinimaxResult uniform = minimax_ellipse(p, Q, testing::tight_lawson());
      LawsonHint spread;
      spread.weights = VectorX::Ones(p.n());
      for (int j = 0; j < p.n(); j += 2) spread.weights(j) = 1e-12;
      const MinimaxResult skewed = minimax_ellipse(p, Q, testing::tight_lawson(), &spread);
      const ProgramResult ref = largest_ellipse(p, Q, ipopt());
      ASSERT_EQ(ref.status, SolveStatus::kOptimal) << ref.solver_status;
      ASSERT_TRUE(uniform.converged);
      ASSERT_TRUE(skewed.converged);
      EXPECT_GT(uniform.qr_iterations, 0);
      EXPECT_LT(uniform.qr_iterations, uniform.iterations);
      for (const MinimaxResult* m : {&uniform, &skewed}) {
        EXPECT_NEAR(m->radius, ref.radius, kAgreement * ref.radius) << "n " << n;
        EXPECT_LE(m->radius, ref.radius * (1 + 1e-8));
        EXPECT_GE(m->upper, ref.radius * (1 - 1e-8));
        // The allocation matrix behind the radius is proper (Fact III.1: M_tt C = H).
        EXPECT_LT((p.M_tt * m->C - p.H).cwiseAbs().maxCoeff(), 1e-9);
      }
    }
  }
}

TEST(Lawson, IllConditionedActuationTakesTheQrRouteAndStaysCertified) {
  // M_tt = U diag(σ) Vᵀ with σ_min / σ_max = 1e-5: cond(P)² = 1e10 exceeds the Cholesky route's
  // bound at any weights, so every iteration takes the QR; the bracket must still hold Ipopt's
  // optimum, and scaling M_tt (and t^h) by 10 must scale the radius by 10 (eq. (28): the
  // radius is homogeneous of degree one in the actuation).
  std::mt19937 gen(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  const int n = 10;
  Eigen::MatrixXd A(6, 6), B(n, 6);
  for (int i = 0; i < 36; ++i) A(i) = nd(gen);
  for (int i = 0; i < n * 6; ++i) B(i) = nd(gen);
  const Eigen::MatrixXd U = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
  const Eigen::MatrixXd V = Eigen::HouseholderQR<Eigen::MatrixXd>(B).householderQ() * Eigen::MatrixXd::Identity(n, 6);
  VectorX s(6);
  s << 10.0, 7.0, 5.0, 2.0, 1.0, 1e-4;
  AllocationProblem ap;
  ap.M_tt = U * s.asDiagonal() * V.transpose();
  ap.u_h = VectorX::Constant(n, 0.5);
  ap.t_h = ap.M_tt * *ap.u_h;
  ap.u_min = 0.0;
  ap.u_max = 1.0;
  const PreparedProblem p = prepare(ap);
  ASSERT_EQ(p.rank, 6);
  const Matrix6 Q = Matrix6::Identity();
  const MinimaxResult m = minimax_ellipse(p, Q, testing::tight_lawson());
  const ProgramResult ref = largest_ellipse(p, Q, ipopt());
  ASSERT_EQ(ref.status, SolveStatus::kOptimal) << ref.solver_status;
  ASSERT_TRUE(m.converged);
  EXPECT_EQ(m.qr_iterations, m.iterations);
  EXPECT_NEAR(m.radius, ref.radius, kAgreement * ref.radius);
  EXPECT_LE(m.radius, ref.radius * (1 + 1e-8));
  EXPECT_GE(m.upper, ref.radius * (1 - 1e-8));
  AllocationProblem scaled = ap;
  scaled.M_tt *= 10.0;
  scaled.t_h *= 10.0;
  const MinimaxResult m10 = minimax_ellipse(prepare(scaled), Q, testing::tight_lawson());
  ASSERT_TRUE(m10.converged);
  EXPECT_NEAR(m10.radius, 10.0 * m.radius, 10.0 * kAgreement * m.radius);
}

}  // namespace
}  // namespace dodeca::allocation
