// Vehicle model (Section II.C, Definition III.1): independent recomputation, closed forms, invariances.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca {
namespace {

// An independent route to M_tt and J from the paper's formulas and docs/notation.md, sharing no code
// with the library: positions from lattice coordinates, rotors from the standard vertices.
struct Independent {
  ActuationMatrix M;
  Matrix3 J;
};

Independent recompute(const Configuration& c) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  Matrix3 R;
  R << 1 / std::sqrt(2.0), -1 / std::sqrt(2.0), 0, 1 / std::sqrt(6.0), 1 / std::sqrt(6.0), -2 / std::sqrt(6.0),
      1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0);
  // The 20 standard vertices, in the library's documented index order.
  std::vector<Vector3> V;
  for (int sx : {1, -1})
    for (int sy : {1, -1})
      for (int sz : {1, -1}) V.emplace_back(sx, sy, sz);
  for (int a : {1, -1})
    for (int b : {1, -1}) {
      V.emplace_back(0, a / phi, b * phi);
      V.emplace_back(a / phi, b * phi, 0);
      V.emplace_back(a * phi, 0, b / phi);
    }
  const double r0 = phi / std::sqrt(3.0 - phi);  // inradius of the standard dodecahedron (edge 2/φ)
  const ModuleParams& P = c.params();
  const int n = c.size();
  std::vector<Vector3> p(n);
  Vector3 mean = Vector3::Zero();
  for (int i = 0; i < n; ++i) {
    const auto& q = c.modules()[i].lattice;
    p[i] = (2.0 / r0) * R * Vector3(q[0], q[1], q[2]) * P.inradius_m;
    mean += p[i] / n;
  }
  Independent out{ActuationMatrix(6, n), Matrix3::Zero()};
  for (int i = 0; i < n; ++i) {
    p[i] -= mean;
    const Vector3 eta = (R * V[c.modules()[i].rotor]).normalized();
    const double eps = c.modules()[i].spin == Spin::kCW ? 1.0 : -1.0;
    out.M.col(i).head<3>() = P.thrust_coefficient_n * eta;                                            // eq. (5)
    out.M.col(i).tail<3>() = P.torque_coefficient_nm * eps * eta + P.thrust_coefficient_n * p[i].cross(eta);  // eq. (6)
    out.J += P.inertia_kgm2 + P.mass_kg * (p[i].dot(p[i]) * Matrix3::Identity() - p[i] * p[i].transpose());  // eq. (4)
  }
  return out;
}

class EveryBuiltin : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryBuiltin, MatchesIndependentComputation) {
  const Configuration c = builtin(GetParam());
  const Independent ind = recompute(c);
  EXPECT_LT((actuation_matrix(c) - ind.M).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((vehicle_inertia(c) - ind.J).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(vehicle_mass(c), c.size() * 1.7);  // eq. (3)
}

TEST_P(EveryBuiltin, InertiaByParallelAxisFromAnotherOrigin) {
  // Second route for eq. (4): point masses about an arbitrary origin, then Steiner to the centre.
  const Configuration c = builtin(GetParam());
  const double m = c.params().mass_kg;
  const Vector3 o(0.37, -1.2, 0.55);
  Matrix3 Jo = Matrix3::Zero();
  for (int i = 0; i < c.size(); ++i) {
    const Vector3 r = c.position_m(i) - o;
    Jo += c.params().inertia_kgm2 + m * (r.squaredNorm() * Matrix3::Identity() - r * r.transpose());
  }
  const double M = vehicle_mass(c);
  const Vector3 d = -o;  // centre of mass relative to o
  const Matrix3 Jc = Jo - M * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose());
  EXPECT_LT((Jc - vehicle_inertia(c)).norm(), 1e-12 * Jc.norm());
}

TEST_P(EveryBuiltin, LatticeTranslationChangesNothing) {
  const Configuration c = builtin(GetParam());
  const Configuration t = c.translated({3, -1, 2});
  EXPECT_LT((actuation_matrix(c) - actuation_matrix(t)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((vehicle_inertia(c) - vehicle_inertia(t)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(hover_feasibility(c).feasible, hover_feasibility(t).feasible);
  EXPECT_EQ(c.num_layers(), t.num_layers());
}

TEST_P(EveryBuiltin, Rotation120PreservesDofSingularValuesAndHover) {
  const Configuration c = builtin(GetParam());
  const Configuration r = c.rotated_120();
  const auto Mc = actuation_matrix(c), Mr = actuation_matrix(r);
  EXPECT_EQ(degrees_of_freedom(Mc), degrees_of_freedom(Mr));
  EXPECT_LT((actuation_singular_values(Mc) - actuation_singular_values(Mr)).norm(), 1e-9);
  EXPECT_EQ(hover_feasibility(c).feasible, hover_feasibility(r).feasible);
  EXPECT_NEAR(hover_feasibility(c).thrust_to_weight, hover_feasibility(r).thrust_to_weight, 1e-7);
  // The inertia rotates: J' = Rz J Rzᵀ; wrenches rotate blockwise.
  const Matrix3 Rz = Eigen::AngleAxisd(2 * M_PI / 3, Vector3::UnitZ()).toRotationMatrix();
  EXPECT_LT((vehicle_inertia(r) - Rz * vehicle_inertia(c) * Rz.transpose()).norm(), 1e-12);
  Matrix6 B = Matrix6::Zero();
  B.topLeftCorner<3, 3>() = Rz;
  B.bottomRightCorner<3, 3>() = Rz;
  EXPECT_LT((Mr - B * Mc).cwiseAbs().maxCoeff(), 1e-10);  // same module order, rotated columns
}

TEST_P(EveryBuiltin, HoverInputSolvesTheHoverEquation) {
  const Configuration c = builtin(GetParam());
  const HoverFeasibility h = hover_feasibility(c);
  ASSERT_TRUE(h.feasible) << h.message;
  EXPECT_LT((actuation_matrix(c) * h.u - hover_wrench(c)).norm(), 1e-6);
  EXPECT_GE(h.u.minCoeff(), c.params().u_min - 1e-9);
  EXPECT_LE(h.u.maxCoeff(), c.params().u_max + 1e-9);
  EXPECT_GE(h.thrust_to_weight, 1.0);
}

INSTANTIATE_TEST_SUITE_P(All, EveryBuiltin,
                         ::testing::Values("quadrotor", "hexarotor", "hexarotor-6dof", "tetra-quad", "tetra-deca",
                                           "tetra-hexadeca", "array-4x4", "omni-12"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (auto& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

TEST(VehicleModel, QuadrotorHoversNearTableTwoInput) {
  // Table II: the quadrotor hovers near u = 0.30; all rotors vertical so u^h = m g / (n k_th).
  const Configuration c = builtin("quadrotor");
  const auto C = dynamics::pseudo_inverse(actuation_matrix(c));
  const Eigen::VectorXd u = C * hover_wrench(c);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(u(i), 1.7 * kGravity / 55.6, 1e-12);
  EXPECT_NEAR(u(0), 0.30, 0.005);
  // Thrust-to-weight of vertical rotors: n k_th u_max / (n m g).
  EXPECT_NEAR(hover_feasibility(c).thrust_to_weight, 55.6 / (1.7 * kGravity), 1e-6);
}

TEST(VehicleModel, SixDofHexarotorNeedsTableTwoInput) {
  // Table II: the 6DOF hexarotor hovers at 0.58 on average.
  const Configuration c = builtin("hexarotor-6dof");
  const Eigen::VectorXd u = dynamics::pseudo_inverse(actuation_matrix(c)) * hover_wrench(c);
  EXPECT_NEAR(u.mean(), 0.58, 0.01);
}

TEST(VehicleModel, NonHoverableIsReportedNotThrown) {
  ModuleParams p;
  p.thrust_coefficient_n = 10.0;  // below the module's weight of 16.7 N
  const Configuration c = builtin("quadrotor", p);
  const HoverFeasibility h = hover_feasibility(c);
  EXPECT_FALSE(h.feasible);
  EXPECT_EQ(h.status, SolveStatus::kInfeasible);
  EXPECT_NEAR(h.thrust_to_weight, 10.0 / (1.7 * kGravity), 1e-6);
}

TEST(VehicleModel, RankThresholdDocumented) {
  // A single vertical module has rank 2 (thrust along z and its drag torque about z): both
  // directions are genuine, the other four singular values vanish to round-off.
  const Configuration c = Configuration::create("one", {{{0, 0, 0}, 0, Spin::kCW}}, ModuleParams{});
  EXPECT_EQ(degrees_of_freedom(actuation_matrix(c)), 1);  // one column: rank 1
  const Configuration quad = builtin("quadrotor");
  const auto s = actuation_singular_values(actuation_matrix(quad));
  EXPECT_GT(s(3), 1e-3 * s(0));  // the weakest genuine direction (yaw by drag)
}

TEST(Projector, FactIII1) {
  for (const char* name : {"quadrotor", "tetra-quad", "omni-12"}) {
    const auto M = actuation_matrix(builtin(name));
    const auto C = dynamics::pseudo_inverse(M);
    const Matrix6 H = dynamics::range_projector(M);
    EXPECT_LT((M * C - H).norm(), 1e-9);
    EXPECT_LT((C * H - C).norm(), 1e-9);
    EXPECT_LT((H * H - H).norm(), 1e-12);
    EXPECT_NEAR(H.trace(), degrees_of_freedom(M), 1e-9);
  }
}

TEST(Projector, OneDecompositionEqualsTheSeparateOnes) {
  // range_decomposition (one SVD) against pseudo_inverse, range_basis and the singular values
  // of the vehicle model, on a 4DOF, a 5DOF-free 6DOF and an over-actuated vehicle.
  for (const char* name : {"quadrotor", "hexarotor-6dof", "omni-12"}) {
    const auto M = actuation_matrix(builtin(name));
    const auto d = dynamics::range_decomposition(M);
    EXPECT_EQ(d.rank, degrees_of_freedom(M)) << name;
    EXPECT_LT((d.pinv - dynamics::pseudo_inverse(M)).norm(), 1e-12) << name;
    const auto K = dynamics::range_basis(M);
    ASSERT_EQ(d.K.cols(), K.cols());
    EXPECT_LT((d.K * d.K.transpose() - K * K.transpose()).norm(), 1e-12) << name;
    EXPECT_LT((d.singular_values - actuation_singular_values(M)).norm(), 1e-9 * d.singular_values(0)) << name;
  }
  EXPECT_THROW((void)dynamics::range_decomposition(ActuationMatrix(6, 0)), InputError);
}

TEST(Projector, DecompositionAgreesWithAnIndependentOneAtEveryWidth) {
  // From 6 columns on the SVD goes through a QR of M_ttᵀ, below it through Eigen's own route: both
  // against Eigen's complete orthogonal decomposition (no SVD) and a plain JacobiSVD, on random
  // matrices of full rank and of rank 3 and 5 (random products), either side of 6 columns.
  std::srand(7);
  for (int n : {1, 3, 5, 6, 7, 12, 40}) {
    for (int rank : {6, 5, 3}) {
      const int k = std::min({rank, n, 6});
      const ActuationMatrix M = Eigen::MatrixXd::Random(6, k) * Eigen::MatrixXd::Random(k, n);
      const auto d = dynamics::range_decomposition(M);
      EXPECT_EQ(d.rank, k) << n << " columns, rank " << rank;
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
      EXPECT_LT((d.singular_values - svd.singularValues()).norm(), 1e-12 * svd.singularValues()(0));
      Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(M);
      cod.setThreshold(1e-9);
      EXPECT_LT((d.pinv - cod.pseudoInverse()).norm(), 1e-8 * d.pinv.norm()) << n << " columns, rank " << rank;
      const Matrix6 H = d.K * d.K.transpose();
      EXPECT_LT((M * d.pinv - H).norm(), 1e-10) << n << " columns, rank " << rank;
      EXPECT_LT((H * M - M).norm(), 1e-12 * M.norm());
      EXPECT_LT((d.K.transpose() * d.K - Eigen::MatrixXd::Identity(k, k)).norm(), 1e-12);
    }
  }
}

/// M_tt = U diag(σ) Vᵀ with random orthonormal U (6 × 6) and V (n × 6), drawn from std::rand in
/// that order, and σ = (40, 30, 22, 15, 9, 40 · ratio): σ_min / σ_max = ratio.
struct Factors {
  Eigen::MatrixXd U, V;
  explicit Factors(int n)
      : U(Eigen::HouseholderQR<Eigen::MatrixXd>(Eigen::MatrixXd::Random(6, 6)).householderQ()),
        V(Eigen::HouseholderQR<Eigen::MatrixXd>(Eigen::MatrixXd::Random(n, 6)).householderQ() *
          Eigen::MatrixXd::Identity(n, 6)) {}
  static Eigen::VectorXd sigma(double ratio) {
    Eigen::VectorXd s(6);
    s << 40.0, 30.0, 22.0, 15.0, 9.0, 40.0 * ratio;
    return s;
  }
  [[nodiscard]] ActuationMatrix matrix(const Eigen::VectorXd& s) const { return U * s.asDiagonal() * V.transpose(); }
};

TEST(Projector, DecompositionOnEitherSideOfTheGramScreen) {
  // A well-conditioned M_tt (σ_min / σ_max ≥ 1e-3) is decomposed, and its DOF decided, from the
  // eigenvalues of M_tt M_ttᵀ, any other by the SVD. M_tt = U diag(σ) Vᵀ with prescribed ratios either side of
  // the screen and of the rank threshold (1e-9): the rank, the singular values and M_tt⁺ must
  // agree with a plain JacobiSVD and Eigen's complete orthogonal decomposition on both routes.
  std::srand(13);
  for (int n : {6, 12, 30}) {
    const Factors F(n);
    for (double ratio : {0.3, 1e-2, 1.2e-3, 0.8e-3, 1e-5, 1e-8, 1e-11}) {
      const Eigen::VectorXd s = Factors::sigma(ratio);
      const ActuationMatrix M = F.matrix(s);
      const auto d = dynamics::range_decomposition(M);
      const int expected_rank = ratio > tol::kRankRelative ? 6 : 5;
      EXPECT_EQ(d.rank, expected_rank) << n << " columns, ratio " << ratio;
      EXPECT_EQ(degrees_of_freedom(M), expected_rank) << n << " columns, ratio " << ratio;
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
      // Relative to σ_max the Gram route's σ_min is accurate to about ε cond: 1e-12 is ample.
      EXPECT_LT((d.singular_values - svd.singularValues()).norm(), 1e-12 * s(0)) << n << ", ratio " << ratio;
      // M_tt⁺ from the factors (σ_6 dropped below the threshold) against the computed one; its
      // norm is 1/σ_min, and its relative error grows with the condition on either route.
      const Eigen::VectorXd s_inv = (s.array() > tol::kRankRelative * s(0)).select(s.cwiseInverse(), 0.0);
      const Eigen::MatrixXd exact = F.V * s_inv.asDiagonal() * F.U.transpose();
      const double rel = (d.pinv - exact).norm() / exact.norm();
      EXPECT_LT(rel, 1e-14 / std::max(ratio, 1e-9)) << n << " columns, ratio " << ratio;
      // H M_tt = M_tt but for the dropped direction.
      const Matrix6 H = d.K * d.K.transpose();
      const double dropped = expected_rank == 6 ? 0.0 : s(5);
      EXPECT_LT((H * M - M).norm(), dropped + 1e-12 * M.norm()) << n << " columns, ratio " << ratio;
      EXPECT_LT((d.K.transpose() * d.K - Eigen::MatrixXd::Identity(d.rank, d.rank)).norm(), 1e-12);
    }
  }
}

TEST(Projector, FullRankGramProvesOnlyWhatTheEigenvaluesProve) {
  // M_tt = U diag(σ) Vᵀ with σ_min / σ_max prescribed: full_rank_gram answers only when rank 6
  // is proven, its bound tr G · tr G⁻¹ ≤ 1 / kGramFullRankRatio being sufficient for the eigenvalue
  // screen (λ_min / λ_max ≥ kGramFullRankRatio; σ² = λ); M_tt⁺ t from it (and M_tt⁺, column by
  // column) agrees with the factors.
  std::srand(29);
  for (int n : {6, 12, 30}) {
    const Factors F(n);
    int answered = 0;
    for (double ratio : {1.0, 0.3, 1e-2, 1e-3, 1e-4, 1e-8, 1e-11}) {
      const Eigen::VectorXd s = Factors::sigma(ratio);
      const ActuationMatrix M = F.matrix(s);
      const auto f = dynamics::full_rank_gram(M);
      const Eigen::VectorXd lambda = s.cwiseAbs2();
      const double bound = lambda.sum() * lambda.cwiseInverse().sum();  // tr G · tr G⁻¹ from the factors
      if (!f) {
        EXPECT_GT(bound * tol::kGramFullRankRatio, 1.0 - 1e-9) << n << " columns, ratio " << ratio;
        continue;
      }
      ++answered;
      EXPECT_LE(bound * tol::kGramFullRankRatio, 1.0 + 1e-9) << n << " columns, ratio " << ratio;
      EXPECT_GE(lambda.minCoeff(), tol::kGramFullRankRatio * lambda.maxCoeff());
      EXPECT_EQ(degrees_of_freedom(M), 6);
      const Eigen::MatrixXd exact = F.V * s.cwiseInverse().asDiagonal() * F.U.transpose();
      AllocationMatrix pinv(M.cols(), 6);  // M_tt⁺ by columns: M_tt⁺ e_i
      for (int i = 0; i < 6; ++i) pinv.col(i) = dynamics::min_norm_solution(M, *f, Wrench::Unit(i));
      EXPECT_LT((pinv - exact).norm(), 1e-14 / ratio * exact.norm()) << n << " columns, ratio " << ratio;
      EXPECT_LT((pinv - dynamics::range_decomposition(M).pinv).norm(), 1e-13 / ratio * exact.norm());
      const Wrench t = Wrench::Random();
      const VectorX u = dynamics::min_norm_solution(M, *f, t);
      EXPECT_LT((u - exact * t).norm(), 1e-14 / ratio * (exact * t).norm()) << n << " columns, ratio " << ratio;
      EXPECT_LT((M * u - t).norm(), 1e-13 * t.norm());
      EXPECT_NEAR(f->trace, lambda.sum(), 1e-12 * lambda.sum());
      EXPECT_LE(s(0), std::sqrt(f->trace) * (1.0 + 1e-15));
    }
    EXPECT_GE(answered, 3) << n << " columns";  // 1, 0.3 and 1e-2 are far inside the bound
  }
  // Rank-deficient, too narrow, and the built-in 4-DOF vehicles: never answered.
  EXPECT_FALSE(dynamics::full_rank_gram(Eigen::MatrixXd::Random(6, 5) * Eigen::MatrixXd::Random(5, 12)));
  EXPECT_FALSE(dynamics::full_rank_gram(ActuationMatrix(Eigen::MatrixXd::Random(6, 5))));
  EXPECT_FALSE(dynamics::full_rank_gram(actuation_matrix(builtin("quadrotor"))));
  EXPECT_FALSE(dynamics::full_rank_gram(actuation_matrix(builtin("array-4x4"))));
  EXPECT_TRUE(dynamics::full_rank_gram(actuation_matrix(builtin("omni-12"))));
  EXPECT_THROW((void)dynamics::full_rank_gram(ActuationMatrix(6, 0)), InputError);
  ActuationMatrix bad = actuation_matrix(builtin("omni-12"));
  bad(2, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)dynamics::full_rank_gram(bad), InputError);
}

}  // namespace
}  // namespace dodeca
