// Eq. (15) and Program III.4: independent quadrature, finite differences, optimality.
#include <gtest/gtest.h>

#include <cmath>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/power.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/status.hpp"
#include "test_helpers.hpp"

namespace dodeca::allocation {
namespace {

/// E|X|^{3/2} by composite Simpson quadrature over μ ± 12 σ (independent of the 1F1 route).
double quadrature_moment(double mu, double v) {
  const double sd = std::sqrt(v);
  const int N = 200000;
  const double a = mu - 12 * sd, b = mu + 12 * sd, h = (b - a) / N;
  double acc = 0.0;
  for (int i = 0; i <= N; ++i) {
    const double x = a + i * h;
    const double f = std::pow(std::abs(x), 1.5) * std::exp(-0.5 * (x - mu) * (x - mu) / v) / (sd * std::sqrt(2 * M_PI));
    acc += f * ((i == 0 || i == N) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
  }
  return acc * h / 3.0;
}

TEST(AbsoluteMoment, MatchesQuadratureOnBothSidesOfTheSwitch) {
  // (μ, v) with z = μ²/(2v) from 0 (pure v^{3/4}) to far in the asymptotic regime.
  for (const auto& [mu, v] : std::vector<std::pair<double, double>>{
           {0.0, 0.04}, {0.3, 0.09}, {0.3, 0.01}, {-0.4, 0.02}, {0.3, 0.0016}, {0.3, 0.0014}, {0.5, 1e-4}}) {
    const double q = quadrature_moment(mu, v);
    EXPECT_NEAR(absolute_moment_3_2(mu, v).value, q, 1e-9 * q) << "mu " << mu << " v " << v;
  }
}

TEST(AbsoluteMoment, SeriesAndKummerFormAgreeAtTheSwitch) {
  // Just below the switch the Boost route is still accurate: compare it with the series slightly
  // above (the function is smooth, so values 1e-6 apart in v differ by ~1e-6 relative).
  const double mu = 0.3;
  const double v_switch = mu * mu / (2 * kPowerAsymptoticZ);
  const AbsoluteMoment lo = absolute_moment_3_2(mu, v_switch * (1 + 1e-9));  // Kummer side
  const AbsoluteMoment hi = absolute_moment_3_2(mu, v_switch * (1 - 1e-9));  // series side
  EXPECT_NEAR(lo.value, hi.value, 1e-10 * lo.value);
  EXPECT_NEAR(lo.d_v, hi.d_v, 1e-7 * std::abs(lo.d_v));
  EXPECT_NEAR(lo.d_vv, hi.d_vv, 1e-5 * std::abs(lo.d_vv));
  EXPECT_DOUBLE_EQ(absolute_moment_3_2(mu, 0.0).value, std::pow(mu, 1.5));
}

TEST(AbsoluteMoment, DerivativesMatchFiniteDifferences) {
  for (const auto& [mu, v] : std::vector<std::pair<double, double>>{{0.3, 0.05}, {0.3, 0.002}, {0.3, 0.0005}}) {
    const double h = 1e-6 * v;
    const AbsoluteMoment m = absolute_moment_3_2(mu, v);
    const double d1 = (absolute_moment_3_2(mu, v + h).value - absolute_moment_3_2(mu, v - h).value) / (2 * h);
    const double d2 = (absolute_moment_3_2(mu, v + h).d_v - absolute_moment_3_2(mu, v - h).d_v) / (2 * h);
    EXPECT_NEAR(m.d_v, d1, 1e-6 * std::abs(d1));
    EXPECT_NEAR(m.d_vv, d2, 1e-5 * std::abs(d2));
  }
}

TEST(ProgramIII4, ImprovesOnPinvAndSphereAndIsLocallyOptimal) {
  const PreparedProblem p = prepare(testing::synthetic_problem(10, 3));
  const Matrix6 Sigma = default_command_covariance(p);
  const ProgramResult r = power_optimal(p, Sigma);
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.solver_status;
  EXPECT_TRUE(r.proper.ok(1e-9));
  EXPECT_NEAR(r.s, max_avg_power(p, r.C, Sigma), 1e-12);
  EXPECT_LE(r.s, max_avg_power(p, dynamics::pseudo_inverse(p.M_tt), Sigma) * (1 + 1e-9));
  EXPECT_LE(r.s, max_avg_power(p, largest_sphere(p).C, Sigma) * (1 + 1e-9));
  // Perturbations within the proper matrices never lower the maximum (convex program).
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.M_tt, Eigen::ComputeFullV);
  const Eigen::MatrixXd N = svd.matrixV().rightCols(p.n() - p.rank);
  std::srand(5);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::MatrixXd Z = Eigen::MatrixXd::Random(N.cols(), 6);
    const AllocationMatrix C = r.C + 1e-4 * r.C.norm() / (N * Z).norm() * N * Z * p.H;
    EXPECT_GE(max_avg_power(p, C, Sigma), r.s * (1 - 1e-7));
  }
}

TEST(ProgramIII4, RejectsCsdpAndNonPsdSigma) {
  const PreparedProblem p = prepare(testing::synthetic_problem(8, 2));
  ProgramOptions o;
  o.solver = Backend::kCsdp;
  EXPECT_THROW((void)power_optimal(p, default_command_covariance(p), o), InputError);
  Matrix6 S = Matrix6::Identity();
  S(5, 5) = -2;
  try {
    (void)power_optimal(p, S);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "Sigma: must be positive semidefinite, smallest eigenvalue -2");
  }
}

}  // namespace
}  // namespace dodeca::allocation
