// Programs III.2 and III.3: two back-ends, Fact III.1, closed-form radius, optimality checks.
#include <gtest/gtest.h>

#include <random>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/status.hpp"
#include "test_helpers.hpp"

namespace dodeca::allocation {
namespace {

// Fact III.1 residual bound: C = D Kᵀ after a minimum-norm equality correction, so the residuals
// are round-off of a few products of O(1) matrices.
constexpr double kFactTol = 1e-9;
// Agreement between Ipopt (tol 1e-10) and CSDP (default objtol 1e-8), relative.
constexpr double kSolverAgreement = 1e-6;

ProgramOptions with(Backend b) {
  ProgramOptions o;
  o.solver = b;
  return o;
}

TEST(ProgramIII2, IpoptAndCsdpAgreeOnSyntheticVehicles) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const PreparedProblem p = prepare(testing::synthetic_problem(10, seed));
    ASSERT_EQ(p.rank, 6);
    const ProgramResult a = largest_sphere(p, with(Backend::kIpopt));
    const ProgramResult b = largest_sphere(p, with(Backend::kCsdp));
    ASSERT_EQ(a.status, SolveStatus::kOptimal) << a.solver_status;
    ASSERT_EQ(b.status, SolveStatus::kOptimal) << b.solver_status;
    EXPECT_NEAR(a.radius, b.radius, kSolverAgreement * a.radius) << "seed " << seed;
    EXPECT_NEAR(a.s * a.radius, 1.0, kSolverAgreement);
    EXPECT_NEAR(b.s * b.radius, 1.0, kSolverAgreement);
    EXPECT_TRUE(a.proper.ok(kFactTol)) << a.proper.allocation_residual << " " << a.proper.proper_residual;
    EXPECT_TRUE(b.proper.ok(kFactTol)) << b.proper.allocation_residual << " " << b.proper.proper_residual;
    // The optimum is at least as good as the Moore–Penrose inverse.
    EXPECT_GE(a.radius,
              ellipse_radius(p, dynamics::pseudo_inverse(p.M_tt), Matrix6::Identity()) * (1 - kSolverAgreement));
  }
}

// The default back-end (certified Lawson bracket) against Ipopt on Programs III.2 and III.3,
// including the built-in omni-12 (n = 12) and larger synthetic vehicles; its bracket must contain
// Ipopt's optimum.
TEST(ProgramIII3, LawsonAgreesWithIpoptAndBracketsIt) {
  std::vector<PreparedProblem> problems;
  for (unsigned seed : {1u, 2u}) problems.push_back(prepare(testing::synthetic_problem(10, seed)));
  problems.push_back(prepare(testing::synthetic_problem(30, 5)));
  problems.push_back(prepare(make_problem(builtin("omni-12"))));
  for (const auto& p : problems) {
    for (const Matrix6& Q : {Matrix6(Matrix6::Identity()), ellipse_Qs(0.5),
                             subspace_projector(Subspace::kTorque3d)}) {
      ProgramOptions lo = with(Backend::kLawson);
      // The Lawson bracket itself, without the Ipopt hand-over. The last digits of the bracket
      // (gap 1e-10) move slowly on the n = 10, seed-1 problems, and how slowly depends on
      // round-off: 783 / 5072 / 3313 iterations (Q = I, Q_s, S_torque) with one SVD of M_tt,
      // 2442 / 947 / 20 899 with another as accurate (the QR-first route of pseudo_inverse.cpp),
      // 3596 / 8791 / 10 304 with the Gram-matrix route there and the Cholesky solves of lawson.cpp.
      lo.lawson_max_iterations = 100000;
      const ProgramResult l = largest_ellipse(p, Q, lo);
      const ProgramResult i = largest_ellipse(p, Q, with(Backend::kIpopt));
      const ProgramResult d = largest_ellipse(p, Q);  // the default (Lawson, Ipopt if it stalls)
      EXPECT_NEAR(d.radius, i.radius, kSolverAgreement * i.radius) << "n " << p.n();
      ASSERT_EQ(l.status, SolveStatus::kOptimal) << l.solver_status;
      ASSERT_EQ(i.status, SolveStatus::kOptimal) << i.solver_status;
      EXPECT_EQ(l.solver, "lawson");
      EXPECT_NEAR(l.radius, i.radius, kSolverAgreement * i.radius) << "n " << p.n();
      EXPECT_LE(l.radius, i.radius * (1 + 1e-8));  // a lower bound (achieved by a proper C)
      EXPECT_GE(l.upper, i.radius * (1 - 1e-8));   // and a certified upper bound
      EXPECT_LE(l.gap, ProgramOptions{}.tolerance);
      EXPECT_TRUE(l.proper.ok(kFactTol)) << l.proper.allocation_residual << " " << l.proper.proper_residual;
    }
  }
  // Largest sphere (Program III.2) is the default back-end's Q = I.
  EXPECT_EQ(ProgramOptions{}.solver, Backend::kLawson);
}

// When the Lawson iteration stops short and Ipopt, handed the program, fails too, the result is
// the Lawson bracket (status limit, a proper C, the optimum inside [radius, upper]), not the
// failed Ipopt point (seen on a 6-module 4DOF vehicle: Diverging_Iterates, radius 5e-5, after a
// bracket tight to 7 digits). Here both are forced: 3 Lawson iterations, 1 Ipopt iteration.
TEST(ProgramIII3, AFailedIpoptHandOverKeepsTheLawsonBracket) {
  const PreparedProblem p = prepare(make_problem(builtin("omni-12")));
  const Matrix6 Q = subspace_projector(Subspace::kTorque3d);
  const ProgramResult opt = largest_ellipse(p, Q, with(Backend::kIpopt));
  ASSERT_EQ(opt.status, SolveStatus::kOptimal) << opt.solver_status;
  ProgramOptions o;
  o.lawson_max_iterations = 3;
  o.max_iterations = 1;
  const ProgramResult r = largest_ellipse(p, Q, o);
  EXPECT_EQ(r.status, SolveStatus::kLimit);
  EXPECT_EQ(r.solver, "lawson");
  EXPECT_NE(r.message.find("Ipopt, handed the program, failed"), std::string::npos) << r.message;
  EXPECT_GT(r.radius, 0.0);
  EXPECT_LE(r.radius, opt.radius * (1 + 1e-8));
  EXPECT_GE(r.upper, opt.radius * (1 - 1e-8));
  EXPECT_TRUE(r.proper.ok(kFactTol)) << r.proper.allocation_residual << " " << r.proper.proper_residual;
}

// Perturbation check of optimality: every proper matrix is C* + E with M_tt E = 0 and E H = E;
// random small such E never enlarge the sphere (the program is convex, so local = global).
TEST(ProgramIII2, NoProperPerturbationImprovesTheRadius) {
  const PreparedProblem p = prepare(testing::synthetic_problem(9, 7));
  const ProgramResult a = largest_sphere(p);
  ASSERT_EQ(a.status, SolveStatus::kOptimal);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.M_tt, Eigen::ComputeFullV);
  const Eigen::MatrixXd N = svd.matrixV().rightCols(p.n() - p.rank);  // null space of M_tt
  std::mt19937 gen(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::MatrixXd Z(N.cols(), 6);
    for (Eigen::Index i = 0; i < Z.size(); ++i) Z.data()[i] = nd(gen);
    const double step = 1e-4 * a.C.norm() / (N * Z).norm();
    const AllocationMatrix C = a.C + step * N * Z * p.H;
    EXPECT_LE(ellipse_radius(p, C, Matrix6::Identity()), a.radius * (1 + 1e-9));
  }
}

TEST(ProgramIII3, EllipseQsAgreesAcrossBackendsAndMatchesClosedForm) {
  const PreparedProblem p = prepare(testing::synthetic_problem(12, 5));
  for (double s : {0.1, 1.0, 10.0}) {
    const Matrix6 Q = ellipse_Qs(s);
    const ProgramResult a = largest_ellipse(p, Q, with(Backend::kIpopt));
    const ProgramResult b = largest_ellipse(p, Q, with(Backend::kCsdp));
    ASSERT_EQ(a.status, SolveStatus::kOptimal);
    ASSERT_EQ(b.status, SolveStatus::kOptimal);
    EXPECT_NEAR(a.radius, b.radius, kSolverAgreement * a.radius) << "s = " << s;
    EXPECT_NEAR(a.s * a.radius, 1.0, kSolverAgreement);
    EXPECT_TRUE(a.proper.ok(kFactTol));
  }
}

// A singular Q (torque projector): only the torque ball counts; it must dominate what any other
// proper matrix achieves on torques, in particular the sphere-optimal one and M_tt⁺.
TEST(ProgramIII3, TorqueProjectorMaximisesTorqueAuthority) {
  const PreparedProblem p = prepare(testing::synthetic_problem(12, 9));
  const Matrix6 S = subspace_projector(Subspace::kTorque3d);
  const ProgramResult a = largest_ellipse(p, S, with(Backend::kIpopt));
  const ProgramResult b = largest_ellipse(p, S, with(Backend::kCsdp));
  ASSERT_EQ(a.status, SolveStatus::kOptimal);
  ASSERT_EQ(b.status, SolveStatus::kOptimal);
  EXPECT_NEAR(a.radius, b.radius, kSolverAgreement * a.radius);
  EXPECT_NEAR(a.radius, ball_radius(p, a.C, S), 1e-9 * a.radius);
  const ProgramResult sph = largest_sphere(p);
  EXPECT_GE(a.radius, ball_radius(p, sph.C, S) * (1 - kSolverAgreement));
  EXPECT_GE(a.radius, ball_radius(p, dynamics::pseudo_inverse(p.M_tt), S));
}

// A module whose hover input is close to a bound has a margin ~1e-3 of the others: Ipopt's
// absolute feasibility tolerance must not let that row exceed its margin (the rows are scaled by
// 1/w_j in the Ipopt back-end). Before the scaling Ipopt reported success 8e-4 short of CSDP on
// a 45-module vehicle of the search.
TEST(ProgramIII3, ModuleNearItsBoundAgreesAcrossBackends) {
  AllocationProblem q = testing::synthetic_problem(12, 9);
  const PreparedProblem base = prepare(q);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(base.M_tt, Eigen::ComputeFullV);
  const VectorX z = svd.matrixV().rightCols(base.n() - base.rank).col(0);  // M_tt z = 0
  // Move u_h along z until the first module comes within kTinyMargin of a bound.
  constexpr double kTinyMargin = 1e-3;
  double step = std::numeric_limits<double>::infinity();
  for (int j = 0; j < base.n(); ++j) {
    if (z(j) > 0) step = std::min(step, (q.u_max - kTinyMargin - base.u_h(j)) / z(j));
    if (z(j) < 0) step = std::min(step, (base.u_h(j) - q.u_min - kTinyMargin) / -z(j));
  }
  q.u_h = VectorX(base.u_h + step * z);
  const PreparedProblem p = prepare(q);
  ASSERT_NEAR(p.margin.minCoeff(), kTinyMargin, 1e-9);
  const Matrix6 S = subspace_projector(Subspace::kTorque3d);
  const ProgramResult a = largest_ellipse(p, S, with(Backend::kIpopt));
  const ProgramResult b = largest_ellipse(p, S, with(Backend::kCsdp));
  // Which kernel OpenBLAS picks decides whether Ipopt meets its tolerance 1e-10 here or stops at
  // its acceptable level (a KKT error within 1e-6): either is an optimum, and what makes it one is
  // checked: the constraints of Fact III.2 hold, and the radius is CSDP's.
  ASSERT_EQ(a.status, SolveStatus::kOptimal) << a.solver_status << ": " << a.message;
  ASSERT_EQ(b.status, SolveStatus::kOptimal) << b.solver_status;
  EXPECT_TRUE(a.proper.ok(kFactTol)) << a.solver_status;
  EXPECT_LE(a.gap, 1e-6) << a.solver_status;
  EXPECT_NEAR(a.radius, b.radius, kSolverAgreement * b.radius) << a.solver_status;
}

TEST(ProgramIII2, EveryBuiltinBothBackends) {
  for (const auto& info : builtin_list()) {
    SCOPED_TRACE(info.name);
    const Configuration c = builtin(info.name);
    // Every built-in hovers with u^h strictly inside the box, so every one is checked.
    const PreparedProblem p = prepare(make_problem(c));
    for (const Matrix6& Q : {Matrix6(Matrix6::Identity()), ellipse_Qs(1.0)}) {
      const ProgramResult a = largest_ellipse(p, Q, with(Backend::kIpopt));
      const ProgramResult b = largest_ellipse(p, Q, with(Backend::kCsdp));
      ASSERT_EQ(a.status, SolveStatus::kOptimal) << a.solver_status;
      ASSERT_EQ(b.status, SolveStatus::kOptimal) << b.solver_status;
      EXPECT_NEAR(a.radius, b.radius, kSolverAgreement * a.radius);
      EXPECT_TRUE(a.proper.ok(kFactTol));
      EXPECT_TRUE(b.proper.ok(kFactTol));
      EXPECT_NEAR(a.radius * a.s, 1.0, kSolverAgreement);
    }
  }
}

TEST(ProgramIII3, BadInputMessages) {
  const PreparedProblem p = prepare(testing::synthetic_problem(8, 1));
  try {
    (void)ellipse_Qs(0.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "s: must be a finite number > 0, got 0");
  }
  Matrix6 Q = Matrix6::Identity();
  Q(0, 0) = -1.0;
  try {
    (void)largest_ellipse(p, Q);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "Q: must be positive semidefinite, smallest eigenvalue -1");
  }
  Q = Matrix6::Identity();
  Q(0, 1) = 0.5;
  try {
    (void)largest_ellipse(p, Q);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "Q: must be symmetric, max |Q - Q^T| = 0.5");
  }
  EXPECT_THROW((void)backend_from_string("mosek"), InputError);
}

TEST(Prepare, HoverInputOnTheBoxIsRejected) {
  AllocationProblem pr = testing::synthetic_problem(8, 1);
  pr.t_h = pr.M_tt * Eigen::VectorXd::Constant(8, 1.0);  // hover only at full throttle
  try {
    (void)prepare(pr);
    FAIL();
  } catch (const InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("is on or outside the input box [0, 1]"), std::string::npos) << e.what();
  }
  pr = testing::synthetic_problem(8, 1);
  pr.u_h = Eigen::VectorXd::Constant(8, 0.2);  // M u_h != t_h
  try {
    (void)prepare(pr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("hover_input: M_tt u^h must equal t^h", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace dodeca::allocation
