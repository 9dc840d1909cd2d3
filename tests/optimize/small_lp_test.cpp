// The dense simplex of the certified branch and bound (src/optimize/small_lp.hpp) against Clp.

#include <gtest/gtest.h>

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <random>

#include "optimize/small_lp.hpp"

namespace dodeca::optimize::detail {
namespace {

/// Clp's optimal value of min cᵀx, A x = b, x ≥ 0, or NaN when it does not end optimal.
double clp_value(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c, int& status) {
  CoinPackedMatrix m(true, 0, 0);
  m.setDimensions(static_cast<int>(A.rows()), 0);
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    std::vector<int> idx;
    std::vector<double> val;
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      idx.push_back(static_cast<int>(i));
      val.push_back(A(i, j));
    }
    m.appendCol(static_cast<int>(idx.size()), idx.data(), val.data());
  }
  std::vector<double> lo(static_cast<std::size_t>(A.cols()), 0.0), hi(static_cast<std::size_t>(A.cols()), COIN_DBL_MAX);
  ClpSimplex lp;
  lp.setLogLevel(0);
  lp.loadProblem(m, lo.data(), hi.data(), c.data(), b.data(), b.data());
  lp.dual();
  status = lp.status();
  return lp.status() == 0 ? lp.objectiveValue() : std::nan("");
}

TEST(SmallLp, RandomLpsAgreeWithClpAndCarryTheirCertificates) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  int optimal = 0, infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 3 + trial % 8, N = m + 5 + trial % 40;
    Eigen::MatrixXd A(m, N);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < N; ++j) A(i, j) = trial % 3 == 0 ? std::round(2.0 * g(rng)) : g(rng);  // integer: degenerate
    A.row(m - 1).setOnes();  // a convexity row bounds the feasible set
    Eigen::VectorXd b(m), c(N);
    for (int i = 0; i < m; ++i) b(i) = trial % 4 == 0 ? 0.0 : g(rng);
    b(m - 1) = 1.0;
    for (int j = 0; j < N; ++j) c(j) = g(rng);
    int clp_status = -1;
    const double want = clp_value(A, b, c, clp_status);
    const SmallLpResult r = solve_small_lp(A, b, c, 5000);
    if (clp_status == 0) {
      ASSERT_EQ(r.status, SmallLpResult::Status::kOptimal) << trial;
      ++optimal;
      EXPECT_NEAR(c.dot(r.x), want, 1e-8 * std::max(1.0, std::abs(want))) << trial;
      EXPECT_LT((A * r.x - b).norm(), 1e-8) << trial;
      EXPECT_GE(r.x.minCoeff(), -1e-9) << trial;
      // Dual feasible (Aᵀy ≤ c) with the same value: y proves the optimum.
      EXPECT_LE((A.transpose() * r.y - c).maxCoeff(), 1e-8) << trial;
      EXPECT_NEAR(b.dot(r.y), want, 1e-8 * std::max(1.0, std::abs(want))) << trial;
    } else if (clp_status == 1) {
      ASSERT_EQ(r.status, SmallLpResult::Status::kInfeasible) << trial;
      ++infeasible;
      // Farkas: Aᵀy ≤ 0 and bᵀy > 0, so no x ≥ 0 has A x = b.
      EXPECT_LE((A.transpose() * r.y).maxCoeff(), 1e-9) << trial;
      EXPECT_GT(b.dot(r.y), 1e-9) << trial;
    }
  }
  EXPECT_GT(optimal, 100);
  EXPECT_GT(infeasible, 10);
}

}  // namespace
}  // namespace dodeca::optimize::detail
